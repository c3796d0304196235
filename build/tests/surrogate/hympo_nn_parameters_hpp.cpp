#include <hympo/nn/parameters.hpp>
#include <hympo/nn/parameters.hpp>  // and twice: include guards work
