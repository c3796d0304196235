#include <hympo/nn/nn.hpp>
#include <hympo/nn/nn.hpp>  // and twice: include guards work
