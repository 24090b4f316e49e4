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

BeamData.__doc__ = """Every beam's data, row ``b`` of each field being beam b's; made by ``model.build``.

Sizes: nb beams, n modal coordinates per beam (axial first, then the transverse modes and any
added shapes), N system coordinates, 3 + n frame coordinates [r0, theta, p] per beam, nq
full-kinematics quadrature points, n1 x n2 plastic cells, P probes, 20 validity stations.

Parameters
----------
length, m, E1, J11 : numpy.ndarray
    Shape (nb,): l (m), the mass m = mu l (kg), its first moment int mu x (kg m) and second
    moment int mu x^2 (kg m^2) about the first end.
E, EI, sigma_y, hardening : numpy.ndarray
    Shape (nb,): Young's modulus (Pa), bending stiffness (N m^2), yield stress (Pa; 0 where
    elastic) and kinematic hardening modulus (Pa).
cell_dV : numpy.ndarray
    Shape (nb,): one plastic cell's volume b (l / n1) (h / n2) (m^3).
root_kind, parent, rot_kind, theta_index : numpy.ndarray
    Shape (nb,), int: the joint holding the first end (``joints.PIN``, ``CLAMP``, ``HINGE``), a
    hinged beam's parent (-1 otherwise), a clamp's rotation kind (``RotationHistory.code``) and the
    frame angle's system coordinate (-1 for a clamped beam).
plastic, n_quad, n1, n2 : numpy.ndarray
    Shape (nb,), int: whether the beam does fibre work (1) or not (0), the full kinematics'
    quadrature points (0 below full stiffening), and its plastic cells along x and through the
    height (0 for an elastic beam).
n_probes, n_layers, n_dense, n_selected : numpy.ndarray
    Shape (nb,), int: the probed sections, each probe's layers, how many of ``dense_columns``
    and of ``selected_rows`` are used.
root_at : numpy.ndarray
    Shape (nb, 2): a pinned or clamped first end's global position (m).
rot_params : numpy.ndarray
    Shape (nb, 5): a clamp's rotation history (``RotationHistory.parameters``).
p_index : numpy.ndarray
    Shape (nb, n), int: each modal coordinate's place among the system coordinates.
dense_columns : numpy.ndarray
    Shape (nb, N), int: the system coordinates where a hinged beam's origin rows of T can be
    non-zero (its ancestors'), the first ``n_dense`` used.
selected_rows, selected_columns : numpy.ndarray
    Shape (nb, 3 + n), int: the rows of T that select one system coordinate each (the frame
    angle's unless clamped, the modes'), and that coordinate, the first ``n_selected`` used, in
    ascending order of the coordinate.
Y1, Y2, Z11, Z12 : numpy.ndarray
    Shape (nb, n): the invariants int mu phi1, int mu phi2 (kg) and int mu x phi1, int mu x phi2
    (kg m) (MODEL.md section 2).
phi1_tip, phi2_tip, dphi2_tip : numpy.ndarray
    Shape (nb, n): phi1, phi2 and phi2' at x = l.
phi1_root, phi2_root, dphi2_root : numpy.ndarray
    Shape (nb, n): the same at x = 0.
W_sum, W_skew : numpy.ndarray
    Shape (nb, n, n): the modal mass W11 + W22 and the Coriolis coupling W12 - W21 (kg).
C, D : numpy.ndarray
    Shape (nb, n, n): the geometric-stiffening invariants int mu (l - x) phi2'^T phi2' (kg/m) and
    1/2 int mu (l^2 - x^2) phi2'^T phi2' (kg).
K : numpy.ndarray
    Shape (nb, n, n): the modal stiffness K_f (N/m).
H_tip, H_root : numpy.ndarray
    Shape (nb, n, n): the foreshortening matrix H at x = l and at x = 0 (where it is zero) (1/m).
N_sym : numpy.ndarray
    Shape (nb, n, n, n): N[i, k, j] + N[k, i, j], N[i, k, j] = int mu phi1_i H_kj, the
    foreshortening's share of M_pp (kg/m).
xq, wq_mu : numpy.ndarray
    Shape (nb, nq): the full kinematics' quadrature points (m) and weights times mu (kg).
phi1q, phi2q : numpy.ndarray
    Shape (nb, nq, n): phi1 and phi2 at those points.
Hq : numpy.ndarray
    Shape (nb, nq, n, n): H at those points (1/m).
cell_dphi1, cell_ddphi2 : numpy.ndarray
    Shape (nb, n, n1): phi1' and phi2'' at the plastic cell columns' centres (1/m, 1/m^2).
cell_y : numpy.ndarray
    Shape (nb, n2): the cell layers' heights from the centre line (m).
probe_x : numpy.ndarray
    Shape (nb, P): the probed sections' positions (m).
probe_phi1, probe_phi2, probe_dphi1, probe_ddphi2 : numpy.ndarray
    Shape (nb, P, n): phi1, phi2, phi1' and phi2'' there.
probe_H : numpy.ndarray
    Shape (nb, P, n, n): H there (1/m).
probe_y : numpy.ndarray
    Shape (nb, n_layers + 2): a probe section's layer heights, then its bottom and top
    surfaces (m).
station_phi2, station_dphi2, station_dphi1 : numpy.ndarray
    Shape (nb, 20, n): phi2, phi2' and phi1' at the validity stations (``validity.STATIONS``).
probe_layer_w : numpy.ndarray
    Shape (nb, n_layers): a probe layer's area, b h / n_layers (m^2).
"""

SystemArrays.__doc__ = """The system's own arrays, as the kernels' ModelRef holds them beside its beams and loads.

Parameters
----------
order : numpy.ndarray
    Shape (nb,), int: the beams, parents before children (``System.order``).
gravity : numpy.ndarray
    Shape (2,): the acceleration of gravity, global components (m/s^2).
Kaa_inv : numpy.ndarray
    Shape (n_alg, n_alg): the inverse axial stiffness of the quasi-static axial coordinates
    (m/N); (1, 1) zeros when the axial modes are dynamic.
"""

LoadData.__doc__ = """The end loads, row ``i`` of each field being load i's.

Parameters
----------
beam : numpy.ndarray
    Shape (n_loads,), int: the loaded beam.
at_tip : numpy.ndarray
    Shape (n_loads,), int: 1 at the tip (x = l), 0 at the root (x = 0).
force : numpy.ndarray
    Shape (n_loads, 2): the full force, global components (N).
moment : numpy.ndarray
    Shape (n_loads,): the full moment (N m).
ramp : numpy.ndarray
    Shape (n_loads,): the linear ramp's duration (s); 0 for none.
"""

Work.__doc__ = """The kinematics of every beam at one state, and the scratch of the reduced equations.

Sizes as in ``BeamData``; n_alg is the number of quasi-static axial coordinates (at least 1).

Parameters
----------
theta, theta_dot : numpy.ndarray
    Shape (nb,): each frame's angle (rad) and rate (rad/s).
r0 : numpy.ndarray
    Shape (nb, 2): each frame's origin, the beam's first end (m).
p, p_dot : numpy.ndarray
    Shape (nb, n): each beam's modal coordinates and their rates.
T : numpy.ndarray
    Shape (nb, 3 + n, N): d [r0, theta, p] / d (system coordinates) per beam.
tau, gam : numpy.ndarray
    Shape (nb, 3 + n): the prescribed velocity and the acceleration terms not in T qm'' (a
    clamp's rotation, the hinges' quadratic velocity terms).
rho, rho_p : numpy.ndarray
    Shapes (2,) and (2, n): a point's frame position (m) and its derivative by p, scratch.
point, point_p : numpy.ndarray
    Shapes (2,) and (2, n): a second such point, scratch.
Mi, Qi : numpy.ndarray
    Shapes (3 + n, 3 + n) and (3 + n,): one beam's mass matrix and right-hand side, scratch.
MT : numpy.ndarray
    Shape (3 + n, N): Mi T, scratch.
Mred, Qred : numpy.ndarray
    Shapes (N, N) and (N,): the reduced mass matrix and right-hand side.
L : numpy.ndarray
    Shape (N, N): the Cholesky factor of Mred.
acc, qm, vm : numpy.ndarray
    Shape (N,): the system coordinates' accelerations, values and rates.
residual : numpy.ndarray
    Shape (n_alg,): the quasi-static axial equations' residual.
scratch : numpy.ndarray
    Shape (8, n): scratch for the full kinematics.
cell_buf : numpy.ndarray
    Shape (4, n1): scratch for the plastic grid.
probe_buf : numpy.ndarray
    Shape (n_layers + 2,): a probe section's plastic strains, scratch.
vi : numpy.ndarray
    Shape (3 + n,): one beam's frame velocity, scratch.
solved_t, solved_y : numpy.ndarray
    Shapes (1,) and (2 n_dyn,): the (t, y) that qm, vm and acc were solved at (NaN t: none yet).
"""

History.__doc__ = """What an accepted step commits: the plastic history and the quasi-static axial solution.

Parameters
----------
eps_p : numpy.ndarray
    Shape (nb, n2, n1): every plastic cell's plastic strain, [layer, column].
probe_eps_p : numpy.ndarray
    Shape (nb, P, n_layers + 2): the probe sections' plastic strains, layers then both surfaces.
plastic_work : numpy.ndarray
    Shape (1,): the plastic work done so far (J).
a_committed : numpy.ndarray
    Shape (n_alg,): the quasi-static axial coordinates at the last accepted step, the next
    solve's start.
"""


# the StructRef types: module-level classes, so that the on-disk cache can name them
_TYPE_PARAMETERS = """
    Parameters
    ----------
    *args, **kwargs
        The fields, a sequence of (name, numba type) pairs, as ``numba.types.StructRef`` takes them.
    """
_PROXY_PARAMETERS = """
    Parameters
    ----------
    *args
        The owner, the namedtuple that keeps the arrays alive, then one borrowed view of each of
        its fields in the table's order (``_as_structs`` makes them).
    """


@structref.register
class ModelRefType(types.StructRef):
    __doc__ = "The numba type of ``ModelRef``.\n" + _TYPE_PARAMETERS


@structref.register
class BeamRefType(types.StructRef):
    __doc__ = "The numba type of ``BeamRef``.\n" + _TYPE_PARAMETERS


@structref.register
class LoadRefType(types.StructRef):
    __doc__ = "The numba type of ``LoadRef``.\n" + _TYPE_PARAMETERS


@structref.register
class WorkRefType(types.StructRef):
    __doc__ = "The numba type of ``WorkRef``.\n" + _TYPE_PARAMETERS


@structref.register
class HistoryRefType(types.StructRef):
    __doc__ = "The numba type of ``HistoryRef``.\n" + _TYPE_PARAMETERS


class ModelRef(structref.StructRefProxy):
    __doc__ = ("The kernels' view of ``ModelData``: the system's arrays and scalars, its beams' and loads' records.\n"
               + _PROXY_PARAMETERS)


class BeamRef(structref.StructRefProxy):
    __doc__ = "The kernels' view of ``BeamData``.\n" + _PROXY_PARAMETERS


class LoadRef(structref.StructRefProxy):
    __doc__ = "The kernels' view of ``LoadData``.\n" + _PROXY_PARAMETERS


class WorkRef(structref.StructRefProxy):
    __doc__ = "The kernels' view of a ``Work``.\n" + _PROXY_PARAMETERS


class HistoryRef(structref.StructRefProxy):
    __doc__ = "The kernels' view of ``History``.\n" + _PROXY_PARAMETERS


for _proxy, _type, _fields in ((BeamRef, BeamRefType, BEAM_FIELDS), (LoadRef, LoadRefType, LOAD_FIELDS),
                               (WorkRef, WorkRefType, WORK_FIELDS), (HistoryRef, HistoryRefType, HISTORY_FIELDS)):
    structref.define_proxy(_proxy, _type, ["owner"] + list(_fields))
structref.define_proxy(ModelRef, ModelRefType, ["owner"] + list(SYSTEM_FIELDS) + ["beams", "loads"] + list(SYSTEM_SCALARS))


class BorrowedArray(types.Array):
    """The numba type of an array view whose memory something else keeps alive.

    Its owner is a record's namedtuple, or the caller of a kernel: numba counts no references to
    it, and its views (``copy`` types them) are borrowed too.

    Sound only where no array is allocated: a new array typed from a borrowed one would never be
    freed. The kernels allocate nothing; they work in the records' arrays.

    Parameters
    ----------
    *args, **kwargs
        ``dtype``, ``ndim``, ``layout`` and optionally ``readonly`` and ``aligned``, as
        ``numba.types.Array`` takes them (numba's type metaclass hides the signature).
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
    """The data model of a ``BorrowedArray``: an array's, with no member to reference-count.

    Parameters
    ----------
    dmm : numba.core.datamodel.DataModelManager
        numba's data model manager.
    fe_type : BorrowedArray
        The array type modelled.
    """

    def traverse(self, builder):
        return []                            # no member holds a counted reference: nothing to incref


@intrinsic
def borrowed(typingctx, arrays):
    """The arrays of a tuple as borrowed views (``BorrowedArray``), for as long as their owner lives.

    The owner is the record that holds them, or the caller that passed them. Called in a kernel
    as ``borrowed(arrays)``; numba passes the typing context itself.

    Parameters
    ----------
    typingctx : numba.core.typing.Context
        numba's typing context.
    arrays : tuple of numpy.ndarray
        The arrays.

    Returns
    -------
    tuple of numpy.ndarray
        Views of the same data, shapes and strides, typed ``BorrowedArray``.
    """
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
ModelData.__doc__ = """The Python side's view of the system: the same fields as the kernels' ModelRef.

Parameters
----------
beams : BeamData
    Every beam's data.
loads : LoadData
    The end loads.
order, gravity, Kaa_inv : numpy.ndarray
    The system's arrays (``SystemArrays``).
level : int
    The stiffening level: ``stiffening.NONE``, ``FIRST_ORDER`` or ``FULL``.
n_dyn : int
    The integrated system coordinates (the rest are quasi-static axial ones).
n_modes : int
    Modal coordinates per beam, n.
n_loads : int
    The number of end loads.
quasi_static_passes : int
    The iterations of the quasi-static axial solve (the ``quasi_static_iterations`` option).
"""


def kernel_records(data: ModelData, hist: History, work: Work, sample_work: Work):
    """The kernels' context, as StructRefs over the same arrays: a kernel's writes show in the namedtuples.

    Parameters
    ----------
    data : ModelData
        The system, its beams and its loads.
    hist : History
        The committed history.
    work : Work
        The right-hand side's and commit's work record.
    sample_work : Work
        The output samples' work record.

    Returns
    -------
    tuple of (ModelRef, HistoryRef, WorkRef, WorkRef)
        The model, the history, the right-hand side's and the samples' work, in that order.
    """
    system = SystemArrays(*(getattr(data, k) for k in SYSTEM_FIELDS))
    scalars = tuple(int(getattr(data, k)) for k in SYSTEM_SCALARS)
    return _as_structs(system, scalars, data.beams, data.loads, hist, work, sample_work)


def allocate(cls, fields: dict, sizes: dict):
    """Zero arrays of every field, their named sizes looked up in ``sizes``.

    ``cls`` is the record's namedtuple (``BeamData``, ``Work``, ...); numpydoc takes a first
    argument of that name for a class method's and leaves it out of the parameters below.

    Parameters
    ----------
    fields : dict
        Its field table: name to (dtype, shape), each dimension a size's name or a number.
    sizes : dict
        The sizes' values by name (beams, modes, coords, ...).

    Returns
    -------
    namedtuple
        A ``cls`` of zero-filled, C-ordered arrays.

    Raises
    ------
    KeyError
        When a field names a size that ``sizes`` lacks.
    """
    return cls(**{name: np.zeros(tuple(sizes[s] if isinstance(s, str) else s for s in shape), dtype)
                  for name, (dtype, shape) in fields.items()})
