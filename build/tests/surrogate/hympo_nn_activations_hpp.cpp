#include <hympo/nn/activations.hpp>
#include <hympo/nn/activations.hpp>  // and twice: include guards work
