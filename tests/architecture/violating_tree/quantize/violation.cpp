// Fixture (never compiled): quantize must not include render/
#include "render/scene/scene.hpp"
