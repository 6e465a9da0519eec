// Fixture (never compiled): codec/jpeg must not include codec/lossless
#include "codec/lossless/rle.hpp"
