// Not compiled: a raster source that includes a repair header, which the layering check must refuse.
#include "raster/grid.h"
#include "repair/validate/footprint.h"
