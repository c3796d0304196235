#include <hympo/core/types.hpp>
#include <hympo/core/types.hpp>  // and twice: include guards work
