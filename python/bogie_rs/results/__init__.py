"""Result objects of bogie_rs's analyses.

Each module here holds the result classes of one analysis: plain data with their display
(``repr`` and ``_repr_html_``), export (``to_pandas``, ``to_xarray``, ``to_dict``) and
``save``/``load``. Nothing in this package computes: it imports only NumPy, the parameter
table, the creep law's plain value (:class:`~bogie_rs.CreepLaw`) and the display and file
helpers (:mod:`.law_files` writes and reads the reading of the creepages and the creep law),
and a ``plot`` method imports the plotting module when it is called; the one method that
runs a computation, :meth:`~bogie_rs.PeriodicOrbit.simulation`, calls the
:func:`bogie_rs.simulate` that ``import bogie_rs`` hands over. The classes are public under
``bogie_rs``; import them from there.
"""
