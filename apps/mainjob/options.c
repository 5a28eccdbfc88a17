/* options.c - the main job's command line, file names and render keys. */
#include "mainjob.h"
#include "../strategy_names.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

const char *mj_strategy_name(IceTEnum strategy)
{
    return named_enum_name(icet_strategy_names(), strategy);
}
const char *mj_single_image_name(IceTEnum strategy)
{
    return named_enum_name(icet_single_image_names(), strategy);
}

void mj_usage(const char *program)
{
    fprintf(stderr,
        "usage: %s [options]   (doc/mainjob.md)\n"
        "  -s, -size WxH|N        image size (768x512)\n"
        "  -volume N|XxYxZ        volume nodes per axis (256)\n"
        "  -blocks N|XxYxZ        blocks per axis (4)\n"
        "  -assign NAME           diagonal (checkerboard-like, default), random (seeded),\n"
        "                         roundrobin, slabs (convex: classic is exact)\n"
        "  -r, -seed S            scene seed: volume and random assignment (1)\n"
        "  -t, -strategy NAME     sequential (default), direct, split, reduce, vtree\n"
        "  -i, -single NAME       automatic (default), bswap, bswap-folding, tree,\n"
        "                         radixk, radixkr\n"
        "  -f, -format F          colour format: float (default) or ubyte\n"
        "  -blend late|early|both layered composites: late (DEPTH_FLOAT), early\n"
        "                         (DEPTH_FLOAT_INTERVAL, fragments that meet blend at\n"
        "                         once) or both (default)\n"
        "  -frames N              frames along an orbit, 360/N degrees apart (1)\n"
        "  -azimuth D, -elevation D   camera of the first frame (30, 20 degrees)\n"
        "  -distance R, -zoom Z   camera distance in bounding-sphere radii (1.8),\n"
        "                         narrowing of the view that fits the volume (1.8)\n"
        "  -threads T             ray-casting threads per rank (cores / ranks)\n"
        "  -o, -out DIR           output folder (out)\n"
        "  -write all|final|none  images written: all (default; also deep EXRs),\n"
        "                         final (no deep EXRs), none (report only)\n"
        "  -save-render DIR       keep every rank's layered render and the ground truth\n"
        "  -load-render DIR       composite renders saved earlier instead of rendering\n"
        "  -check-classic         fail unless the classic error is clearly larger\n"
        "  -check-deep            read every deep EXR back and compare its samples\n"
        "  -q                     no progress on stderr\n", program);
}

/* "N" or "AxBxC" into three ints (sep 'x'). */
static int parse_triple(const char *s, int v[3])
{
    char tail;
    int n = sscanf(s, "%dx%dx%d%c", &v[0], &v[1], &v[2], &tail);
    if (n == 1) {
        v[1] = v[2] = v[0];
        return 0;
    }
    return n == 3 ? 0 : -1;
}

static int parse_size(const char *s, int *w, int *h)
{
    char tail;
    int n = sscanf(s, "%dx%d%c", w, h, &tail);
    if (n == 1) *h = *w;
    return n == 1 || n == 2 ? 0 : -1;
}

static int parse_int(const char *s, int lo, int hi, int *v)
{
    char *end;
    long x;
    errno = 0;
    x = strtol(s, &end, 10);
    if (errno || end == s || *end || x < lo || x > hi) return -1;
    *v = (int)x;
    return 0;
}

static int parse_double(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end == s || *end ? -1 : 0;
}

static void defaults(mj_options *o)
{
    memset(o, 0, sizeof(*o));
    o->width = 768;
    o->height = 512;
    o->vol[0] = o->vol[1] = o->vol[2] = 256;
    o->blocks[0] = o->blocks[1] = o->blocks[2] = 4;
    o->frames = 1;
    o->assign = SCENE_ASSIGN_DIAGONAL;
    o->seed = 1;
    o->azimuth = 30.0;
    o->elevation = 20.0;
    o->distance = 1.8;
    o->zoom = 1.8;
    o->step = 0.5f;
    o->opacity = 0.3f;
    o->strategy = ICET_STRATEGY_SEQUENTIAL;
    o->single_image = ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC;
    o->float_colour = 1;
    o->blend = MJ_BLEND_BOTH;
    o->write = MJ_WRITE_ALL;
    o->out_dir = "out";
}

/* One option with its value; returns 0, or -1 if it is unknown or bad. */
static int take(mj_options *o, const char *a, const char *v)
{
    int i;
    if (!strcmp(a, "s") || !strcmp(a, "size"))
        return parse_size(v, &o->width, &o->height);
    if (!strcmp(a, "volume")) return parse_triple(v, o->vol);
    if (!strcmp(a, "blocks")) return parse_triple(v, o->blocks);
    if (!strcmp(a, "assign")) return scene_assign_parse(v, &o->assign);
    if (!strcmp(a, "r") || !strcmp(a, "seed")) {
        char *end;
        o->seed = strtoull(v, &end, 10);
        return end == v || *end ? -1 : 0;
    }
    if (!strcmp(a, "t") || !strcmp(a, "strategy")) return named_enum_lookup(icet_strategy_names(), v, &o->strategy);
    if (!strcmp(a, "i") || !strcmp(a, "single"))
        return named_enum_lookup(icet_single_image_names(), v, &o->single_image);
    if (!strcmp(a, "f") || !strcmp(a, "format")) {
        if (!strcmp(v, "float")) o->float_colour = 1;
        else if (!strcmp(v, "ubyte")) o->float_colour = 0;
        else return -1;
        return 0;
    }
    if (!strcmp(a, "blend")) {
        if (!strcmp(v, "late")) o->blend = MJ_BLEND_LATE;
        else if (!strcmp(v, "early")) o->blend = MJ_BLEND_EARLY;
        else if (!strcmp(v, "both")) o->blend = MJ_BLEND_BOTH;
        else return -1;
        return 0;
    }
    if (!strcmp(a, "frames")) return parse_int(v, 1, 3600, &o->frames);
    if (!strcmp(a, "azimuth")) return parse_double(v, &o->azimuth);
    if (!strcmp(a, "elevation")) return parse_double(v, &o->elevation);
    if (!strcmp(a, "distance")) return parse_double(v, &o->distance);
    if (!strcmp(a, "zoom")) return parse_double(v, &o->zoom);
    if (!strcmp(a, "threads")) return parse_int(v, 0, 64, &o->threads);
    if (!strcmp(a, "o") || !strcmp(a, "out")) { o->out_dir = v; return 0; }
    if (!strcmp(a, "save-render")) { o->save_dir = v; return 0; }
    if (!strcmp(a, "load-render")) { o->load_dir = v; return 0; }
    if (!strcmp(a, "write")) {
        static const char *const names[] = {"none", "final", "all"};
        for (i = 0; i < 3; i++)
            if (!strcmp(v, names[i])) { o->write = i; return 0; }
        return -1;
    }
    return -1;
}

int mj_parse_options(int argc, char **argv, mj_options *o, int loud)
{
    int i, a;
    defaults(o);
    for (i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (arg[0] != '-' || arg[1] == '\0') goto bad;
        arg += arg[1] == '-' ? 2 : 1;          /* -name and --name alike */
        if (!strcmp(arg, "q")) { o->quiet = 1; continue; }
        if (!strcmp(arg, "check-classic")) { o->check_classic = 1; continue; }
        if (!strcmp(arg, "check-deep")) { o->check_deep = 1; continue; }
        if (i + 1 >= argc || take(o, arg, argv[i + 1])) goto bad;
        i++;
    }
    if (o->width < 1 || o->height < 1 || o->width > 16384 || o->height > 16384) {
        if (loud) fprintf(stderr, "mainjob: each image side must be in 1..16384\n");
        return -1;
    }
    for (a = 0; a < 3; a++) {
        if (o->vol[a] < 2 || o->vol[a] > 4096 || o->blocks[a] < 1
            || o->blocks[a] > o->vol[a] - 1) {
            if (loud) fprintf(stderr, "mainjob: volume sides 2..4096 nodes, blocks"
                              " 1..(nodes - 1) per axis\n");
            return -1;
        }
    }
    if (!(o->distance > 1.05 && o->distance < 1e6) || !(o->zoom >= 0.1 && o->zoom <= 100.0)) {
        if (loud) fprintf(stderr, "mainjob: -distance must exceed 1.05, -zoom be in 0.1..100\n");
        return -1;
    }
    if (o->save_dir && o->load_dir) {
        if (loud) fprintf(stderr, "mainjob: -save-render and -load-render exclude each other\n");
        return -1;
    }
    return 0;
bad:
    if (loud) fprintf(stderr, "mainjob: bad argument \"%s\"\n", argv[i]);
    return -1;
}

void mj_render_key(const mj_options *o, int num_ranks, int rank, int frame,
                   char *key, size_t size)
{
    const double az = o->azimuth + 360.0 * frame / o->frames;
    char who[32];
    if (rank < 0) snprintf(who, sizeof(who), "ground truth");
    else snprintf(who, sizeof(who), "rank %d of %d", rank, num_ranks);
    snprintf(key, size,
             "mainjob render 1: %s; volume %dx%dx%d seed %llu; blocks %dx%dx%d %s; "
             "image %dx%d; azimuth %.9g elevation %.9g distance %.9g zoom %.9g; "
             "step %.9g opacity %.9g",
             who, o->vol[0], o->vol[1], o->vol[2], o->seed, o->blocks[0],
             o->blocks[1], o->blocks[2], scene_assign_name(o->assign), o->width,
             o->height, az, o->elevation, o->distance, o->zoom, (double)o->step,
             (double)o->opacity);
}

void mj_path(char *buf, size_t size, const char *dir, const char *stem,
             int frame, int frames, const char *ext)
{
    if (frame < 0 || frames <= 1) snprintf(buf, size, "%s/%s.%s", dir, stem, ext);
    else snprintf(buf, size, "%s/%s_f%03d.%s", dir, stem, frame, ext);
}

int mj_make_directory(const char *path)
{
    char partial[4096];
    size_t i, n = strlen(path);
    if (n == 0 || n >= sizeof(partial)) {
        fprintf(stderr, "mainjob: bad folder name \"%s\"\n", path);
        return -1;
    }
    for (i = 1; i <= n; i++) {
        if (path[i] != '/' && path[i] != '\0') continue;
        memcpy(partial, path, i);
        partial[i] = '\0';
        if (mkdir(partial, 0777) != 0 && errno != EEXIST) {
            perror(partial);
            return -1;
        }
    }
    return 0;
}
