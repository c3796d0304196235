#include <hympo/core/rng.hpp>
#include <hympo/core/rng.hpp>  // and twice: include guards work
