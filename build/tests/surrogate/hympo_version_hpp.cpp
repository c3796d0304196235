#include <hympo/version.hpp>
#include <hympo/version.hpp>  // and twice: include guards work
