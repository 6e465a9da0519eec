// Fixture (never compiled): color must not include codec/
#include "codec/lossless/container.hpp"
