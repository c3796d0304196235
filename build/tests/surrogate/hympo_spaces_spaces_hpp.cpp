#include <hympo/spaces/spaces.hpp>
#include <hympo/spaces/spaces.hpp>  // and twice: include guards work
