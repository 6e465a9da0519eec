// Fixture (never compiled): codec/lossless must not include codec/jpeg
#include "codec/jpeg/dct.hpp"
