#include <hympo/distributions/hybrid.hpp>
#include <hympo/distributions/hybrid.hpp>  // and twice: include guards work
