// Fixture (never compiled): the shared scene must not include a renderer
#include "render/ray/tracer.hpp"
