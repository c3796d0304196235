#include <hympo/distributions/gaussian.hpp>
#include <hympo/distributions/gaussian.hpp>  // and twice: include guards work
