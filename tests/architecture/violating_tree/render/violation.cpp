// Fixture (never compiled): render must not include quantize/
#include "quantize/palette.hpp"
