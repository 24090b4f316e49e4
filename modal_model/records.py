"""What the compiled kernels read and write: plain arrays, declared in one field table per record.

numba types a plain array by its dtype and number of dimensions, so the sizes below (mode
count, grid, quadrature points, probes, coordinates, beams, loads) are run-time values and one
compile of every kernel serves every system. (A record array would carry its sub-array
shapes in its dtype, and every new shape would compile anew.)

Each table maps a field to its dtype and its shape in named sizes; ``allocate`` makes the
zero-filled, C-ordered arrays for given sizes as a namedtuple, which Python code reads. The
kernels get the same arrays as a numba StructRef (``kernel_records``): one pointer per record,
where a namedtuple of sixty arrays would be passed as some five hundred machine arguments to
every call and would triple the compile. The StructRef holds the namedtuple, which keeps the
arrays alive, and views of them typed ``BorrowedArray``: an array type whose values carry no
reference count. Reading a field, taking a beam's row of it or passing it on then costs
nothing but the load. An owned array would cost two atomic counter updates per read (which,
measured, more than doubled the time of the modal right-hand side), and even a view with no
owner costs two calls of numba's counting functions, which LLVM may not inline (9 % of the
double pendulum's run). A beam's data is row ``b`` of every field of ``BeamData``, so a kernel
takes the system's beams and an index.
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import njit, types
from numba.core.datamodel.models import ArrayModel
from numba.experimental import structref
from numba.extending import intrinsic, register_model
from numba.np.arrayobj import make_array, populate_array

F8, I8 = np.float64, np.int64

_BEAM_SCALARS_F8 = ("length", "m", "E1", "J11", "E", "EI", "sigma_y", "hardening", "cell_dV")
# root_kind: joints.PIN / CLAMP / HINGE; theta_index: the frame angle's coordinate (-1 for a clamp);
# plastic: does fibre work; n_quad: full-kinematics Gauss points (0 below full stiffening);
# n1, n2: plastic cells (0 for an elastic beam); n_dense: how many of dense_columns are used
_BEAM_SCALARS_I8 = ("root_kind", "parent", "rot_kind", "theta_index", "plastic", "n_quad", "n1", "n2",
                    "n_probes", "n_layers", "n_dense", "n_selected")
_BEAM_VECTORS = ("Y1", "Y2", "Z11", "Z12", "phi1_tip", "phi2_tip", "dphi2_tip", "phi1_root", "phi2_root",
                 "dphi2_root")
# W_sum = W11 + W22 (the modal mass), W_skew = W12 - W21 (the Coriolis coupling), formed once
_BEAM_MATRICES = ("W_sum", "W_skew", "C", "D", "K", "H_tip", "H_root")

BEAM_FIELDS = {
    **{k: (F8, ("beams",)) for k in _BEAM_SCALARS_F8},
    **{k: (I8, ("beams",)) for k in _BEAM_SCALARS_I8},
    "root_at": (F8, ("beams", 2)),
    "rot_params": (F8, ("beams", 5)),
    "p_index": (I8, ("beams", "modes")),            # each modal coordinate's place in the coordinates
    "dense_columns": (I8, ("beams", "coords")),     # where a hinged beam's origin rows of T can be non-zero
    # the rows of T that select one coordinate each (the frame angle's unless clamped, the modes'), and
    # that coordinate; n_selected of them, in ascending order of the coordinate
    "selected_rows": (I8, ("beams", "frame")),
    "selected_columns": (I8, ("beams", "frame")),
    **{k: (F8, ("beams", "modes")) for k in _BEAM_VECTORS},
    **{k: (F8, ("beams", "modes", "modes")) for k in _BEAM_MATRICES},
    "N_sym": (F8, ("beams", "modes", "modes", "modes")),
    "xq": (F8, ("beams", "quad")),
    "wq_mu": (F8, ("beams", "quad")),
    "phi1q": (F8, ("beams", "quad", "modes")),
    "phi2q": (F8, ("beams", "quad", "modes")),
    "Hq": (F8, ("beams", "quad", "modes", "modes")),
    "cell_dphi1": (F8, ("beams", "modes", "columns")),
    "cell_ddphi2": (F8, ("beams", "modes", "columns")),
    "cell_y": (F8, ("beams", "layers")),
    "probe_x": (F8, ("beams", "probes")),
    "probe_phi1": (F8, ("beams", "probes", "modes")),
    "probe_phi2": (F8, ("beams", "probes", "modes")),
    "probe_dphi1": (F8, ("beams", "probes", "modes")),
    "probe_ddphi2": (F8, ("beams", "probes", "modes")),
    "probe_H": (F8, ("beams", "probes", "modes", "modes")),
    "probe_y": (F8, ("beams", "probe_fibres")),     # the section's layers, then its two surfaces
    # where each sample checks the deformation against the model's validity limits (validity.STATIONS)
    "station_phi2": (F8, ("beams", "stations", "modes")),
    "station_dphi2": (F8, ("beams", "stations", "modes")),
    "station_dphi1": (F8, ("beams", "stations", "modes")),
    "probe_layer_w": (F8, ("beams", "probe_layers")),
}

LOAD_FIELDS = {
    "beam": (I8, ("loads",)),
    "at_tip": (I8, ("loads",)),
    "force": (F8, ("loads", 2)),
    "moment": (F8, ("loads",)),
    "ramp": (F8, ("loads",)),
}

# the kinematics of every beam at one state, and scratch for the reduced equations
WORK_FIELDS = {
    "theta": (F8, ("beams",)),
    "theta_dot": (F8, ("beams",)),
    "r0": (F8, ("beams", 2)),
    "p": (F8, ("beams", "modes")),
    "p_dot": (F8, ("beams", "modes")),
    "T": (F8, ("beams", "frame", "coords")),
    "tau": (F8, ("beams", "frame")),
    "gam": (F8, ("beams", "frame")),
    "rho": (F8, (2,)),
    "rho_p": (F8, (2, "modes")),
    "point": (F8, (2,)),
    "point_p": (F8, (2, "modes")),
    "Mi": (F8, ("frame", "frame")),
    "Qi": (F8, ("frame",)),
    "MT": (F8, ("frame", "coords")),
    "Mred": (F8, ("coords", "coords")),
    "Qred": (F8, ("coords",)),
    "L": (F8, ("coords", "coords")),
    "acc": (F8, ("coords",)),
    "qm": (F8, ("coords",)),
    "vm": (F8, ("coords",)),
    "residual": (F8, ("algebraic",)),
    "scratch": (F8, (8, "modes")),
    "cell_buf": (F8, (4, "columns")),
    "probe_buf": (F8, ("probe_fibres",)),
    "vi": (F8, ("frame",)),
    "solved_t": (F8, (1,)),                         # the (t, y) that qm, vm and acc were solved at
    "solved_y": (F8, ("state",)),
}

# what an accepted step commits; a beam's grid is [layer, column] (see plasticity.add_force)
HISTORY_FIELDS = {
    "eps_p": (F8, ("beams", "layers", "columns")),
    "probe_eps_p": (F8, ("beams", "probes", "probe_fibres")),
    "plastic_work": (F8, (1,)),
    "a_committed": (F8, ("algebraic",)),
}

# the system as a whole; level: stiffening.NONE / FIRST_ORDER / FULL, n_dyn: the integrated coordinates
SYSTEM_FIELDS = {
    "order": (I8, ("beams",)),                      # parents before children
    "gravity": (F8, (2,)),
    "Kaa_inv": (F8, ("algebraic", "algebraic")),    # inverse axial stiffness of quasi-static axial modes
}
SYSTEM_SCALARS = ("level", "n_dyn", "n_modes", "n_loads", "quasi_static_passes")

BeamData = namedtuple("BeamData", list(BEAM_FIELDS))
SystemArrays = namedtuple("SystemArrays", list(SYSTEM_FIELDS))
LoadData = namedtuple("LoadData", list(LOAD_FIELDS))
Work = namedtuple("Work", list(WORK_FIELDS))
History = namedtuple("History", list(HISTORY_FIELDS))


# the StructRef types: module-level classes, so that the on-disk cache can name them
@structref.register
class ModelRefType(types.StructRef):
    pass


@structref.register
class BeamRefType(types.StructRef):
    pass


@structref.register
class LoadRefType(types.StructRef):
    pass


@structref.register
class WorkRefType(types.StructRef):
    pass


@structref.register
class HistoryRefType(types.StructRef):
    pass


class ModelRef(structref.StructRefProxy):
    pass


class BeamRef(structref.StructRefProxy):
    pass


class LoadRef(structref.StructRefProxy):
    pass


class WorkRef(structref.StructRefProxy):
    pass


class HistoryRef(structref.StructRefProxy):
    pass


for _proxy, _type, _fields in ((BeamRef, BeamRefType, BEAM_FIELDS), (LoadRef, LoadRefType, LOAD_FIELDS),
                               (WorkRef, WorkRefType, WORK_FIELDS), (HistoryRef, HistoryRefType, HISTORY_FIELDS)):
    structref.define_proxy(_proxy, _type, ["owner"] + list(_fields))
structref.define_proxy(ModelRef, ModelRefType, ["owner"] + list(SYSTEM_FIELDS) + ["beams", "loads"] + list(SYSTEM_SCALARS))


class BorrowedArray(types.Array):
    """A view of memory that something else keeps alive (a record's namedtuple, or the caller of a
    kernel): numba counts no references to it, and its views (``copy`` types them) are borrowed too.

    Sound only where no array is allocated: a new array typed from a borrowed one would never be
    freed. The kernels allocate nothing; they work in the records' arrays.
    """

    def __init__(self, dtype, ndim, layout, readonly=False, aligned=True):
        super().__init__(dtype, ndim, layout, readonly=readonly, aligned=aligned,
                         name=f"borrowed array({dtype}, {ndim}d, {layout})")

    def copy(self, dtype=None, ndim=None, layout=None, readonly=None):
        return BorrowedArray(self.dtype if dtype is None else dtype, self.ndim if ndim is None else ndim,
                             self.layout if layout is None else layout,
                             not self.mutable if readonly is None else readonly, self.aligned)


@register_model(BorrowedArray)
class BorrowedArrayModel(ArrayModel):
    def traverse(self, builder):
        return []                            # no member holds a counted reference: nothing to incref


@intrinsic
def borrowed(typingctx, arrays):
    """The arrays of a tuple as borrowed views (``BorrowedArray``), for as long as their owner lives:
    the record that holds them, or the caller that passed them."""
    def codegen(context, builder, signature, args):
        views = []
        for i, array_type in enumerate(signature.args[0]):
            source = make_array(array_type)(context, builder, value=builder.extract_value(args[0], i))
            view = make_array(array_type)(context, builder)
            populate_array(view, data=source.data, shape=source.shape, strides=source.strides,
                           itemsize=source.itemsize, meminfo=None)
            views.append(view._getvalue())
        return context.make_tuple(builder, signature.return_type, views)
    views = [BorrowedArray(a.dtype, a.ndim, a.layout, not a.mutable, a.aligned) for a in arrays]
    return types.BaseTuple.from_types(views)(arrays), codegen


@njit(cache=True)
def _as_structs(system, scalars, beams, loads, hist, work, sample_work):
    model = ModelRef(system, *borrowed(system), BeamRef(beams, *borrowed(beams)), LoadRef(loads, *borrowed(loads)),
                     *scalars)
    return model, HistoryRef(hist, *borrowed(hist)), WorkRef(work, *borrowed(work)), \
        WorkRef(sample_work, *borrowed(sample_work))


# the Python side's view of the system: the same fields as the kernels' ModelRef
ModelData = namedtuple("ModelData", ["beams", "loads"] + list(SYSTEM_FIELDS) + list(SYSTEM_SCALARS))


def kernel_records(data: ModelData, hist: History, work: Work, sample_work: Work):
    """The kernels' context (model, history, the right-hand side's and the samples' work), as
    StructRefs over the same arrays: a kernel's writes show in the namedtuples."""
    system = SystemArrays(*(getattr(data, k) for k in SYSTEM_FIELDS))
    scalars = tuple(int(getattr(data, k)) for k in SYSTEM_SCALARS)
    return _as_structs(system, scalars, data.beams, data.loads, hist, work, sample_work)


def allocate(cls, fields: dict, sizes: dict):
    """Zero arrays of every field, their named sizes looked up in ``sizes``."""
    return cls(**{name: np.zeros(tuple(sizes[s] if isinstance(s, str) else s for s in shape), dtype)
                  for name, (dtype, shape) in fields.items()})
