# The sample slice the quick start runs on.
name: mortar
image: mortier_2d.pgm          # relative to this file
pixel_size_mm: 0.2
pixel_size_is_assumption: true
pixel_size_note: >
  The source states no physical pixel size. 0.2 mm per pixel is an assumption made for the
  demonstration: it puts the slice's grains in the 2-12 mm aggregate range of the reference
  paper (a 50 x 60 mm field). Give your own pixel size for your own scans.
slice: null                    # a 2-D image; give an index for a 3-D stack
source: >
  Real X-ray CT slice of mortar, tutorial image of the Pink image-processing library
  (ESIEE, M. Couprie and H. Talbot), tutorial/python/MC-TP5/images/mortier_2d.pgm.
  See PROVENANCE.md beside this file.
licence: CeCILL v2.0 (CeCILL.txt beside this file)
