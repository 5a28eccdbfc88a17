/* mainjob.h - the main job's pieces (doc/mainjob.md): command line,
 * compositing through IceT, outputs and report. */
#ifndef MAINJOB_H
#define MAINJOB_H

#include <IceT.h>

#include "camera.h"
#include "decomposition.h"
#include "raycast.h"
#include "volume.h"

/* Which image files a run writes. */
enum { MJ_WRITE_NONE = 0, MJ_WRITE_FINAL, MJ_WRITE_ALL };
/* Which layered composites a frame gets (bits): late blending (depth
 * FLOAT, every fragment blended at the last stage) and early blending
 * (DEPTH_FLOAT_INTERVAL: fragments whose intervals meet are blended as
 * soon as they are merged). */
enum { MJ_BLEND_LATE = 1, MJ_BLEND_EARLY = 2, MJ_BLEND_BOTH = 3 };

typedef struct mj_options {
    int width, height, vol[3], blocks[3], frames, threads, quiet;
    scene_assign assign;
    unsigned long long seed;
    double azimuth, elevation, distance, zoom;
    float step, opacity;
    IceTEnum strategy, single_image;
    int float_colour;
    int blend;                     /* MJ_BLEND_* */
    int write;                     /* MJ_WRITE_* */
    int check_classic;             /* also require the classic artefact */
    int check_deep;                /* read the deep EXRs back and compare */
    const char *out_dir, *save_dir, *load_dir;
} mj_options;

/* 0, or -1 on a bad command line (message on stderr when loud). */
int mj_parse_options(int argc, char **argv, mj_options *o, int loud);
void mj_usage(const char *program);
const char *mj_strategy_name(IceTEnum strategy);
const char *mj_single_image_name(IceTEnum strategy);
/* Key of a stored render (store.h): everything the pixels depend on. */
void mj_render_key(const mj_options *o, int num_ranks, int rank, int frame,
                   char *key, size_t size);
/* out_dir/stem[_fNNN].ext into buf; frame < 0 or a 1-frame run: no suffix. */
void mj_path(char *buf, size_t size, const char *dir, const char *stem,
             int frame, int frames, const char *ext);
int mj_make_directory(const char *path);

/* Phases of one composite, from IceT's timing state after the call. */
enum { MJ_T_COMPRESS, MJ_T_COMPOSITE, MJ_T_MERGE, MJ_T_BLEND, MJ_T_COLLECT,
       MJ_T_TOTAL, MJ_NUM_TIMES };
typedef struct mj_composite {
    double seconds[MJ_NUM_TIMES];  /* slowest rank */
    double bytes_sent;             /* sum over ranks */
    double fragments_blended;      /* ICET_LAYER_FRAGMENTS_BLENDED, sum over ranks */
    int icet_error;                /* some rank saw an IceT error */
} mj_composite;

/* IceT context set-up for the run's tile, strategies and formats. */
void mj_icet_setup(const mj_options *o);
/* Composites this rank's layered image, late blending (depth FLOAT) or
 * early (DEPTH_FLOAT_INTERVAL from mine->depth and mine->back, which it
 * then needs); rank 0 gets the result as RGBA float into `result`
 * (w*h*4).  Collective. */
void mj_composite_layered(const mj_options *o, const scene_decomp *d,
                          const scene_camera *cam, const scene_layered *mine,
                          int early, float *result, mj_composite *stats);
/* Composites this rank's pre-blended image in `order` (front first). */
void mj_composite_classic(const mj_options *o, const scene_decomp *d,
                          const scene_camera *cam, const float *flat,
                          const int *order, float *result, mj_composite *stats);

/* Results of one frame (rank 0). */
typedef struct mj_frame {
    double azimuth;
    double render, generate, preblend;          /* seconds, slowest rank */
    double truth;                               /* its render (rank 0) */
    mj_composite layered, early, classic;       /* layered: late blending */
    double err_layered[2], err_early[2], err_classic[2];   /* RMSE, max */
    double bound, bound_early;                  /* allowed max errors */
} mj_frame;

typedef struct mj_run {
    const mj_options *opt;
    int num_ranks, face_contacts, total_layers;
    double truth_generate;                      /* whole volume, once */
    int unordered;                              /* strategy ignores the order */
    int *layers;                                /* per rank, largest over frames */
    const int *order;                           /* of the last frame */
    mj_frame *frames;
    int failures;
} mj_run;

/* Final images of a frame (PNG + EXR) and the side-by-side picture;
 * layered (late) or early may be NULL when that mode did not run. */
int mj_write_frame_images(const mj_options *o, int frame, const float *truth,
                          const float *layered, const float *early,
                          const float *classic);
/* The allowed layered error for a pixel with at most `fragments`. */
double mj_layered_bound(int fragments, int float_colour);
/* The same for early blending (in bytes every early blend rounds once). */
double mj_early_bound(int fragments, int float_colour);
/* Table on stdout and report.json in the output folder. */
void mj_print_report(const mj_run *run);
int mj_write_json(const mj_run *run);

#endif
