#include <hympo/spaces/categorical.hpp>
#include <hympo/spaces/categorical.hpp>  // and twice: include guards work
