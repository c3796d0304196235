#include <hympo/spaces/continuous.hpp>
#include <hympo/spaces/continuous.hpp>  // and twice: include guards work
