#include <hympo/spaces/hybrid.hpp>
#include <hympo/spaces/hybrid.hpp>  // and twice: include guards work
