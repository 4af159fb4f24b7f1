// placeholder, replaced below
#include "lang/expr/scalarize.hpp"
