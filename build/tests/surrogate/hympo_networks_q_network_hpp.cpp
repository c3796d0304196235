#include <hympo/networks/q_network.hpp>
#include <hympo/networks/q_network.hpp>  // and twice: include guards work
