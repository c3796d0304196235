#include <hympo/distributions/categorical.hpp>
#include <hympo/distributions/categorical.hpp>  // and twice: include guards work
