/* timing_options.h - the command line of layered_timing (its options
 * are described at the top of layered_timing.c). */
#ifndef TIMING_OPTIONS_H
#define TIMING_OPTIONS_H

#include "strategy_names.h"

#include <IceT.h>

#include <stddef.h>

#define MAX_LIST 16

/* Layer modes of -layers: the tight count plus pad >= 0, or one per block. */
#define PAD_BLOCKS (-1)

/* Methods of -methods (bits of options.methods). */
#define M_CLASSIC 1                /* icetCompositeImage, pre-blended */
#define M_LATE 2                   /* layered, DEPTH_FLOAT ("layered") */
#define M_EARLY 4                  /* layered, DEPTH_FLOAT_INTERVAL */

/* options.si[] index the single-image names of strategy_names.h. */

typedef struct options {
    int width, height, vol[3], views, repeat, warmup, threads, accuracy, quiet;
    int blocks[MAX_LIST], num_blocks, pad[MAX_LIST], num_pad; /* layer modes */
    int si[MAX_LIST], num_si, ubyte[2], num_formats;
    int all_formats[MAX_LIST];     /* per entry of si: run every format */
    double zoom[MAX_LIST];
    int num_zoom;
    int methods;                   /* M_* bits, default all */
    double azimuth, elevation, distance;
    float opacity, step, mix, band_lo, band_hi;
    unsigned long long seed;
    const char *csv, *rounds;      /* -csv, -rounds files or NULL */
} options;

/* 0, or -1 on a bad or unknown option. */
int ts_parse_options(int argc, char **argv, options *o);
void ts_usage(const char *program);
/* "tight", "blocks" or "+K" for a layer mode. */
void ts_layer_mode_name(int pad, char *buf, size_t size);

#endif
