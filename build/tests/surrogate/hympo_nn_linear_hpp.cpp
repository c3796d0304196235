#include <hympo/nn/linear.hpp>
#include <hympo/nn/linear.hpp>  // and twice: include guards work
