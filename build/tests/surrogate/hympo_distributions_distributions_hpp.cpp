#include <hympo/distributions/distributions.hpp>
#include <hympo/distributions/distributions.hpp>  // and twice: include guards work
