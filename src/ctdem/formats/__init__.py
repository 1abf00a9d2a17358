"""One module per file kind that ctdem writes or reads, each the one place its layout lives.

:mod:`.hdf5` holds what every HDF5 file shares (units in attributes, provenance, atomic
writes); :mod:`.image` reads CT images; :mod:`.phases`, :mod:`.assembly`, :mod:`.specimen`,
:mod:`.sim` and :mod:`.metrics` are the stage outputs of docs/file-formats.md;
:mod:`.packing_csv` is the CSV that ``ctdem import`` reads; :mod:`.vtk` the folder of VTK files
that ``ctdem export`` writes for ParaView.
"""
