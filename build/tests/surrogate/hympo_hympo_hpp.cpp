#include <hympo/hympo.hpp>
#include <hympo/hympo.hpp>  // and twice: include guards work
