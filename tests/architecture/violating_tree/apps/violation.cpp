// Fixture (never compiled): a detail/ header is private to its folder
#include "codec/jpeg/detail/dct_impl.hpp"
