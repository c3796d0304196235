#include <hympo/core/error.hpp>
#include <hympo/core/error.hpp>  // and twice: include guards work
