/* timing_options.c - command line parsing of layered_timing. */
#define _POSIX_C_SOURCE 200809L

#include "timing_options.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int parse_int_list(const char *s, int *out, int lo)
{
    int n = 0;
    while (*s && n < MAX_LIST) {
        char *end;
        long v = strtol(s, &end, 10);
        if (end == s || v < lo || v > 1 << 16) return -1;
        out[n++] = (int)v;
        s = *end == ',' ? end + 1 : end;
        if (*end && *end != ',') return -1;
    }
    return n > 0 && !*s ? n : -1;
}

static int parse_double_list(const char *s, double *out)
{
    int n = 0;
    while (*s && n < MAX_LIST) {
        char *end;
        double v = strtod(s, &end);
        if (end == s || !(v > 0.0)) return -1;
        out[n++] = v;
        if (*end && *end != ',') return -1;
        s = *end == ',' ? end + 1 : end;
    }
    return n > 0 && !*s ? n : -1;
}

static int parse_names(const char *s, int *out)
{
    char buf[256], *tok, *save = NULL;
    int n = 0, k;
    if (strlen(s) >= sizeof(buf)) return -1;
    strcpy(buf, s);
    for (tok = strtok_r(buf, ",", &save); tok && n < MAX_LIST;
         tok = strtok_r(NULL, ",", &save)) {
        const named_enum *names = icet_single_image_names();
        for (k = 0; names[k].name && strcmp(names[k].name, tok); k++) {}
        if (!names[k].name) return -1;
        out[n++] = k;
    }
    return n > 0 ? n : -1;
}

/* "tight", "blocks", "+K" (K >= 1), comma separated. */
static int parse_layer_modes(const char *s, int *out)
{
    char buf[256], *tok, *save = NULL;
    int n = 0;
    if (strlen(s) >= sizeof(buf)) return -1;
    strcpy(buf, s);
    for (tok = strtok_r(buf, ",", &save); tok && n < MAX_LIST;
         tok = strtok_r(NULL, ",", &save)) {
        char *end;
        if (!strcmp(tok, "tight")) out[n] = 0;
        else if (!strcmp(tok, "blocks")) out[n] = PAD_BLOCKS;
        else if (tok[0] == '+' && (out[n] = (int)strtol(tok + 1, &end, 10)) > 0
                 && out[n] <= 1024 && !*end) {}
        else return -1;
        n++;
    }
    return n > 0 ? n : -1;
}

void
ts_layer_mode_name(int pad, char *buf, size_t size)
{
    if (pad == PAD_BLOCKS) snprintf(buf, size, "blocks");
    else if (pad == 0) snprintf(buf, size, "tight");
    else snprintf(buf, size, "+%d", pad);
}

/* "classic", "layered" (or "late"), "early", comma separated: M_* bits. */
static int parse_methods(const char *s)
{
    char buf[256], *tok, *save = NULL;
    int bits = 0;
    if (strlen(s) >= sizeof(buf)) return -1;
    strcpy(buf, s);
    for (tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (!strcmp(tok, "classic")) bits |= M_CLASSIC;
        else if (!strcmp(tok, "layered") || !strcmp(tok, "late")) bits |= M_LATE;
        else if (!strcmp(tok, "early")) bits |= M_EARLY;
        else return -1;
    }
    return bits > 0 ? bits : -1;
}

static int parse_formats(const char *s, int *out)
{
    if (!strcmp(s, "float")) { out[0] = 0; return 1; }
    if (!strcmp(s, "ubyte")) { out[0] = 1; return 1; }
    if (!strcmp(s, "float,ubyte")) { out[0] = 0; out[1] = 1; return 2; }
    if (!strcmp(s, "ubyte,float")) { out[0] = 1; out[1] = 0; return 2; }
    return -1;
}

int
ts_parse_options(int argc, char **argv, options *o)
{
    int i, n, fsi[MAX_LIST], num_fsi = -1;
    memset(o, 0, sizeof(*o));
    o->width = 1920;
    o->height = 1080;
    o->vol[0] = o->vol[1] = o->vol[2] = 64;
    o->views = 4;
    o->repeat = 3;
    o->warmup = 1;
    o->accuracy = 1;
    o->num_blocks = parse_int_list("1,2,4,8,16", o->blocks, 1);
    o->num_pad = 1;
    o->num_si = parse_names("radixk", o->si);
    o->num_formats = 1;
    o->zoom[0] = 2.0;
    o->num_zoom = 1;
    o->azimuth = 30.0;
    o->elevation = 20.0;
    o->distance = 1.8;
    o->opacity = 0.3f;
    o->step = 1.0f;
    o->mix = 0.6f;
    o->band_lo = 0.0f;
    o->band_hi = 1.0f;
    o->seed = 1;
    o->methods = M_CLASSIC | M_LATE | M_EARLY;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (!strcmp(a, "-q")) { o->quiet = 1; continue; }
        if (!strcmp(a, "-no-accuracy")) { o->accuracy = 0; continue; }
        if (v == NULL) return -1;
        if (!strcmp(a, "-size")) {
            bad = sscanf(v, "%dx%d", &o->width, &o->height) != 2 || o->width < 1
                  || o->height < 1 || o->width > 8192 || o->height > 8192;
        } else if (!strcmp(a, "-volume")) {
            n = sscanf(v, "%dx%dx%d", &o->vol[0], &o->vol[1], &o->vol[2]);
            if (n == 1) o->vol[1] = o->vol[2] = o->vol[0];
            bad = n != 1 && n != 3;
        } else if (!strcmp(a, "-blocks")) {
            bad = (o->num_blocks = parse_int_list(v, o->blocks, 1)) < 0;
        } else if (!strcmp(a, "-layers")) {
            bad = (o->num_pad = parse_layer_modes(v, o->pad)) < 0;
        } else if (!strcmp(a, "-si")) {
            bad = (o->num_si = parse_names(v, o->si)) < 0;
        } else if (!strcmp(a, "-formats-si")) {
            bad = (num_fsi = parse_names(v, fsi)) < 0;
        } else if (!strcmp(a, "-formats")) {
            bad = (o->num_formats = parse_formats(v, o->ubyte)) < 0;
        } else if (!strcmp(a, "-methods")) {
            bad = (o->methods = parse_methods(v)) < 0;
        } else if (!strcmp(a, "-zoom")) {
            bad = (o->num_zoom = parse_double_list(v, o->zoom)) < 0;
        } else if (!strcmp(a, "-views")) {
            bad = (o->views = atoi(v)) < 1;
        } else if (!strcmp(a, "-repeat")) {
            bad = (o->repeat = atoi(v)) < 1;
        } else if (!strcmp(a, "-warmup")) {
            bad = (o->warmup = atoi(v)) < 0;
        } else if (!strcmp(a, "-band")) {
            bad = sscanf(v, "%f:%f", &o->band_lo, &o->band_hi) != 2
                  || !(o->band_lo < o->band_hi);
        } else if (!strcmp(a, "-opacity")) o->opacity = (float)atof(v);
        else if (!strcmp(a, "-step")) o->step = (float)atof(v);
        else if (!strcmp(a, "-mix")) o->mix = (float)atof(v);
        else if (!strcmp(a, "-seed")) o->seed = strtoull(v, NULL, 10);
        else if (!strcmp(a, "-azimuth")) o->azimuth = atof(v);
        else if (!strcmp(a, "-elevation")) o->elevation = atof(v);
        else if (!strcmp(a, "-distance")) o->distance = atof(v);
        else if (!strcmp(a, "-threads")) o->threads = atoi(v);
        else if (!strcmp(a, "-csv")) o->csv = v;
        else if (!strcmp(a, "-rounds")) o->rounds = v;
        else bad = 1;
        if (bad) return -1;
        i++;
    }
    for (i = 0; i < o->num_si; i++) {
        o->all_formats[i] = num_fsi < 0;
        for (n = 0; n < num_fsi; n++) o->all_formats[i] |= fsi[n] == o->si[i];
    }
    return 0;
}

void
ts_usage(const char *program)
{
    fprintf(stderr,
        "usage: %s [-size WxH] [-volume N|XxYxZ] [-blocks LIST] [-si LIST]\n"
        "       [-formats float|ubyte|float,ubyte] [-formats-si LIST] [-layers LIST]\n"
        "       [-methods classic,layered,early]\n"
        "       [-zoom LIST] [-views V] [-repeat R] [-warmup W] [-band LO:HI]\n"
        "       [-opacity A] [-step S] [-mix F] [-seed S] [-azimuth DEG]\n"
        "       [-elevation DEG] [-distance R] [-threads T] [-no-accuracy]\n"
        "       [-csv FILE] [-rounds FILE] [-q]\n"
        "  defaults: -size 1920x1080 -volume 64 -step 1 -blocks 1,2,4,8,16 -si radixk\n"
        "            -formats float -layers tight -zoom 2 -views 4 -repeat 3 -warmup 1\n"
        "            -methods classic,layered,early (layered = late blending; also 'late')\n"
        "  -layers items: tight, blocks (one per block of the rank), +K (K empty)\n"
        "  single-image strategies: automatic bswap bswap-folding tree radixk radixkr\n",
        program);
}
