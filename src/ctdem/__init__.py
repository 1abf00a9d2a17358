"""ctdem: from a micro-CT slice of concrete to a DEM size-effect report.

The package is organised by pipeline stage (``segment``, ``pack``, ``specimen``,
``dem``, ``analysis``, ``report``); every stage is a function on arrays plus a
``ctdem <verb>`` command line.  All physical quantities are SI inside.
"""

__version__ = "0.1.0"
