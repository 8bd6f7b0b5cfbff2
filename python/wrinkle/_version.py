"""Version of the Python binding.  Must equal WR_VERSION_STRING in
include/wrinkle/version.h (a test pins this) and wr_version() of the loaded
library (checked at import)."""
__version__ = "0.1.0"
