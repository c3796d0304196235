#include <hympo/networks/policy_network.hpp>
#include <hympo/networks/policy_network.hpp>  // and twice: include guards work
