#include "optimizer/optimize.h"
