// Fixture for the architecture test: codec/ must not include render/. This file is never
// compiled; check_includes.cmake must reject the tree that holds it.
#include "render/scene.hpp"
