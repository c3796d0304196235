#include <hympo/networks/networks.hpp>
#include <hympo/networks/networks.hpp>  // and twice: include guards work
