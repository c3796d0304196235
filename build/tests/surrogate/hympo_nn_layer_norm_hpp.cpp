#include <hympo/nn/layer_norm.hpp>
#include <hympo/nn/layer_norm.hpp>  // and twice: include guards work
