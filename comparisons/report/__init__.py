"""The validation report: the pipeline that runs and compares (``pipeline``), the paper's claims
(``claims``), the pages (``pages``) and what they are made of (``figures``, ``pictures``,
``beam_pictures``, ``html``)."""
