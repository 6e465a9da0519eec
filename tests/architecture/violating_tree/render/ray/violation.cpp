// Fixture (never compiled): the ray tracer must not include the rasterizer
#include "render/raster/context.hpp"
