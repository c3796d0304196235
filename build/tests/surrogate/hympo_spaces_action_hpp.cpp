#include <hympo/spaces/action.hpp>
#include <hympo/spaces/action.hpp>  // and twice: include guards work
