#include <hympo/spaces/concepts.hpp>
#include <hympo/spaces/concepts.hpp>  // and twice: include guards work
