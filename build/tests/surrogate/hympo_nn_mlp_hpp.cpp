#include <hympo/nn/mlp.hpp>
#include <hympo/nn/mlp.hpp>  // and twice: include guards work
