// Fixture (never compiled): the image core must not include colour science
#include "color/lab.hpp"
