#include <hympo/nn/adam.hpp>
#include <hympo/nn/adam.hpp>  // and twice: include guards work
