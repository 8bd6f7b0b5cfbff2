/* libwrinkle version: the single source of truth, read by the Makefile
 * (soname libwrinkle.so.MAJOR) and by the Python binding via wr_version(). */
#ifndef WRINKLE_VERSION_H
#define WRINKLE_VERSION_H

#define WR_VERSION_MAJOR 0
#define WR_VERSION_MINOR 1
#define WR_VERSION_PATCH 0

#define WR_VERSION_STR_(x) #x
#define WR_VERSION_STR(x) WR_VERSION_STR_(x)
#define WR_VERSION_STRING                                                   \
    WR_VERSION_STR(WR_VERSION_MAJOR) "." WR_VERSION_STR(WR_VERSION_MINOR) "." \
        WR_VERSION_STR(WR_VERSION_PATCH)
#define WR_VERSION_NUMBER \
    (WR_VERSION_MAJOR * 10000 + WR_VERSION_MINOR * 100 + WR_VERSION_PATCH)

#endif
