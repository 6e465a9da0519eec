// Fixture (never compiled): codec/entropy must not include codec/lossless
#include "codec/lossless/chain.hpp"
