// Fixture (never compiled): the rasterizer must not include the ray tracer
#include "render/ray/bvh.hpp"
