// Fixture for the architecture test: codec/ must not include render/. This file is never
// compiled; check_includes.cmake must report every file of this tree.
#include "render/scene/scene.hpp"
