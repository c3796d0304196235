#include <hympo/nn/gemm.hpp>
#include <hympo/nn/gemm.hpp>  // and twice: include guards work
