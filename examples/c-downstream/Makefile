# A downstream project: builds locate.c against an installed shorefix found by
# pkg-config, linked shared and static.
#
#   make PKG_CONFIG_PATH=PREFIX/lib/pkgconfig      # build/locate-shared, build/locate-static
#
# The shared program carries an rpath to the library's folder, so it runs
# without LD_LIBRARY_PATH; the static one needs no libshorefix at run time.

PKG_CONFIG ?= pkg-config
BUILD      ?= build
CC         ?= cc
CFLAGS     ?= -O2 -g
CFLAGS     += -std=c11 -Wall -Wextra -Werror -pedantic

export PKG_CONFIG_PATH

SHOREFIX_CFLAGS := $(shell $(PKG_CONFIG) --cflags shorefix)
SHOREFIX_LIBDIR := $(shell $(PKG_CONFIG) --variable=libdir shorefix)
SHOREFIX_LIBS   := $(shell $(PKG_CONFIG) --libs shorefix) -Wl,-rpath,$(SHOREFIX_LIBDIR)
# --static adds Libs.private; -l:libshorefix.a picks the archive over the
# shared library in the same folder.
SHOREFIX_STATIC := $(patsubst -lshorefix,-l:libshorefix.a,$(shell $(PKG_CONFIG) --static --libs shorefix))

ifeq ($(SHOREFIX_LIBDIR),)
$(error pkg-config does not find shorefix: set PKG_CONFIG_PATH=PREFIX/lib/pkgconfig)
endif

.PHONY: all clean
all: $(BUILD)/locate-shared $(BUILD)/locate-static

$(BUILD):
	mkdir -p $@

$(BUILD)/locate-shared: locate.c | $(BUILD)
	$(CC) $(CFLAGS) $(SHOREFIX_CFLAGS) -o $@ $< $(SHOREFIX_LIBS)

$(BUILD)/locate-static: locate.c | $(BUILD)
	$(CC) $(CFLAGS) $(SHOREFIX_CFLAGS) -o $@ $< $(SHOREFIX_STATIC)

clean:
	rm -rf $(BUILD)
