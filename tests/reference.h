/* reference.h - an independent, serial reference for images, compositing
 * and the sparse byte formats, written plainly (double precision, no
 * library code) so library results can be checked against it.
 *
 * Conventions.
 *  - ref_image holds premultiplied RGBA (4 doubles a pixel) and a depth
 *    (1 double a pixel), pixels in the library's order (rows bottom first).
 *  - Z_BUFFER: a pixel is empty iff depth >= 1.  Of two pixels the strictly
 *    nearer (smaller depth) wins; on a tie the FIRST argument is kept.
 *    The library keeps the front argument of a sparse-with-sparse
 *    composite and the destination of a composite into a full image
 *    (src/ice-t/composite.c), so tests pass that image first.
 *  - BLEND: front over back = front + back*(1 - front.alpha), per channel.
 *  - Library-format buffers ("raw"): RGBA_UBYTE 4 bytes, RGBA_FLOAT 4
 *    floats, RGB_FLOAT 3 floats, NONE nothing; DEPTH_FLOAT 1 float.
 *    Conversion to bytes rounds to nearest and clamps to [0, 255].
 */

#ifndef ICET_TEST_REFERENCE_H
#define ICET_TEST_REFERENCE_H

#include <IceT.h>
#include <stddef.h>

#include "harness.h"

typedef struct {
    int width, height;
    double *color;   /* 4 per pixel, premultiplied R, G, B, A */
    double *depth;   /* 1 per pixel; >= 1 is empty in Z_BUFFER mode */
} ref_image;

/* Transparent black, depth 1.  Returns 0 if out of memory or w*h < 0. */
int ref_image_init(ref_image *img, int width, int height);
void ref_image_free(ref_image *img);
int ref_image_copy(ref_image *dest, const ref_image *src); /* inits dest */
static inline int ref_num_pixels(const ref_image *img)
{
    return img->width * img->height;
}

/* ---- compositing (double precision) ---------------------------------- */

/* out = front over back; out may alias either. */
void ref_over(const double front[4], const double back[4], double out[4]);
/* Per pixel; out may alias a or b.  Sizes must agree. */
void ref_z_composite(const ref_image *a, const ref_image *b, ref_image *out);
void ref_blend_composite(const ref_image *front, const ref_image *back,
                         ref_image *out);
/* n images; order[k] = index of the k-th image from the front.  Z: the
 * nearest wins, ties go to the image earliest in `order`.  out must not
 * alias the inputs. */
void ref_blend_ordered(const ref_image *images, const int *order, int n,
                       ref_image *out);
void ref_z_ordered(const ref_image *images, const int *order, int n,
                   ref_image *out);
/* Every pixel := pixel over bg (BLEND background correction). */
void ref_correct_background(ref_image *img, const double bg[4]);
/* Z_BUFFER output: empty pixels get colour bg and depth 1. */
void ref_fill_empty(ref_image *img, const double bg[4]);

/* ---- conversion ------------------------------------------------------ */

size_t ref_color_bytes(IceTEnum color_format);  /* 0 for NONE/unknown */
size_t ref_depth_bytes(IceTEnum depth_format);
unsigned char ref_to_ubyte(double v);           /* round to nearest, clamp */
/* Writes the library's arrays of an image (either pointer may be NULL to
 * skip it).  RGB_FLOAT drops alpha. */
void ref_image_export(const ref_image *img, IceTEnum color_format,
                      IceTEnum depth_format, void *color_out,
                      float *depth_out);
/* Reads library arrays; RGB_FLOAT gives alpha 1, colour NONE transparent
 * black, depth NONE depth 1.  NULL pointers leave that part unchanged. */
void ref_image_import(ref_image *img, IceTEnum color_format,
                      IceTEnum depth_format, const void *color,
                      const float *depth);
/* Largest |a - b| over all channels (colour) / pixels (depth). */
double ref_max_color_diff(const ref_image *a, const ref_image *b);
double ref_max_depth_diff(const ref_image *a, const ref_image *b);

/* ---- sparse encodings ---------------------------------------------------
 *
 * Both start with the 28-byte header of seven native IceTInt fields: magic
 * (0x004D6000 classic, 0x004D6001 layered), colour format, depth format,
 * width, height, pixel capacity, bytes used (header included).  Then runs,
 * native endian, unaligned:
 *   classic: u32 inactive, u32 active, active records (colour, then depth)
 *   layered: u32 inactive, u32 active, u32 fragments, then per active
 *            pixel an IceTLayerCount n and n fragments (colour, float depth)
 * The encoders loop "run header, maximal inactive stretch, maximal active
 * stretch" until all pixels are consumed: a 0-pixel image has no run, an
 * all-empty one a single (n, 0[, 0]) run, and an image ending in active
 * pixels no trailing run. */

/* Bound of icetSparseImageBufferSizeType for a record of this size. */
long long ref_sparse_bound(size_t record_bytes, long long num_pixels);

/* Encodes raw library arrays exactly as icetCompressImage does (sparse
 * image format of IceTDevImage.h).
 * Z_BUFFER: active iff depth < 1, record = colour + depth, header depth
 * format = depth_format.  BLEND: active iff alpha != 0 (RGBA formats
 * only), record = colour only, header depth format = NONE.  Field 5 of the
 * header is max_pixels (the library's buffer capacity).  Returns the byte
 * count, or 0 if `out_size` is too small or the formats/mode are invalid. */
size_t ref_encode_sparse(IceTEnum mode, IceTEnum color_format,
                         IceTEnum depth_format, int width, int height,
                         int max_pixels, const void *color,
                         const float *depth, void *out, size_t out_size);

/* A decoded sparse image: per pixel an active flag and, for active
 * pixels, the record (colour then depth) copied out in raw form. */
typedef struct {
    IceTEnum color_format, depth_format;
    int width, height, max_pixels, byte_size;
    int num_runs;
    unsigned char *active;   /* width*height flags */
    unsigned char *color;    /* width*height*colour bytes; 0 where inactive */
    float *depth;            /* width*height; 1 where inactive; NULL if NONE */
} ref_sparse;

/* Parses a classic sparse buffer strictly: magic, known formats, runs
 * covering exactly width*height pixels, bytes used == field 6 <= buf_size.
 * Zero-length runs are accepted anywhere.  Returns 1 and fills `out`
 * (free with ref_sparse_free), or 0 and a reason in `why` (may be NULL). */
int ref_decode_sparse(const void *buf, size_t buf_size, ref_sparse *out,
                      const char **why);
void ref_sparse_free(ref_sparse *s);
/* Active pixels of a decoded image into a ref_image; inactive pixels get
 * colour bg and depth 1 (what icetDecompressImage writes). */
void ref_sparse_to_image(const ref_sparse *s, const double bg[4],
                         ref_image *img);

/* Encodes a layered fragment buffer as the sparse layered stream of
 * IceTDevImage.h (BLEND rules): colour of (pixel p, layer l) at element
 * p*num_layers + l, depth likewise; a pixel's fragments are copied up to
 * its first empty one (alpha 0); a pixel is active iff it has at least
 * one.  Counts are IceTLayerCount, native endian, unaligned.  Returns
 * bytes or 0 (buffer too small, bad format, or a count that does not fit
 * IceTLayerCount). */
size_t ref_encode_sparse_layered(IceTEnum color_format, int width,
                                 int height, int num_layers, int max_pixels,
                                 const void *color, const float *depth,
                                 void *out, size_t out_size);

/* A decoded sparse layered image: per pixel its fragment count and the
 * index of its first fragment in color/depth (fragments stored in stream
 * order, so a pixel's fragments are consecutive). */
typedef struct {
    IceTEnum color_format;
    int width, height, max_pixels, byte_size;
    int num_runs, num_fragments;
    int *counts;             /* width*height */
    int *first;              /* width*height */
    unsigned char *color;    /* num_fragments * colour bytes */
    float *depth;            /* num_fragments */
} ref_sparse_layered;

/* Parses a sparse layered stream strictly (magic 0x004D6001, depth FLOAT,
 * runs covering width*height pixels, a run's fragment total equal to the
 * sum of its counts whenever it has active pixels, bytes used == field 6
 * <= buf_size).  Returns 1 and fills `out` (free with
 * ref_sparse_layered_free), or 0 and a reason. */
int ref_decode_sparse_layered(const void *buf, size_t buf_size,
                              ref_sparse_layered *out, const char **why);
void ref_sparse_layered_free(ref_sparse_layered *s);

/* ---- layered pixels ---------------------------------------------------- */

/* Blends n fragments (raw colour of color_format, float depth) of one
 * pixel over bg, back to front after sorting by depth (nearest first;
 * -0 == +0); equal depths are ordered by their raw colour bytes
 * (memcmp, smaller first) so the result does not depend on input order. */
void ref_blend_fragments(IceTEnum color_format, const void *colors,
                         const float *depths, int n, const double bg[4],
                         double out[4]);

/* ---- random images ------------------------------------------------------ */

typedef struct {
    IceTEnum mode;          /* empty: Z_BUFFER depth 1, BLEND alpha 0 */
    IceTEnum color_format;  /* values are exact in this format */
    IceTEnum depth_format;  /* DEPTH_NONE: depth stays 1 (BLEND only) */
    double density;         /* fraction of active pixels, 0..1 */
    int run_length;         /* mean length of an active run, >= 1 */
    int depth_levels;       /* 0: any float depth; k: one of k levels (ties) */
    int garbage;            /* Z_BUFFER: empty pixels carry random colours */
} ref_random_spec;

/* Fills img (already initialised to the wanted size).  Colours are
 * premultiplied (channel <= alpha) and exactly representable in the
 * format: k/255 for RGBA_UBYTE, floats otherwise; RGB_FLOAT gets alpha 1.
 * Active depths are floats in [0, 1). */
void ref_random_image(th_rng *rng, const ref_random_spec *spec,
                      ref_image *img);

/* Random layered fragment buffer (raw, see ref_encode_sparse_layered):
 * each pixel gets 0..num_layers fragments (none with probability
 * 1 - density), front to back by depth, then empty slots (all zero colour,
 * depth 1).  Colour format RGBA_UBYTE or RGBA_FLOAT. */
void ref_random_layers(th_rng *rng, IceTEnum color_format, int width,
                       int height, int num_layers, double density,
                       void *color, float *depth);


/* ---- intervals (early blending, DEPTH_FLOAT_INTERVAL) -------------------
 *
 * A fragment of a decomposed volume covers the depths [front, back] of its
 * ray.  Library buffers hold, at element p*L + l, the raw colour and the
 * two floats {front, back}.  The rule's order of a pixel's fragments:
 * front (-0 == +0), then back, then the raw colour bytes (memcmp, smaller
 * first), then a front of -0 before one of +0. */

typedef struct {
    unsigned char color[16]; /* raw colour in the format */
    float front, back;
    int rank;                /* the rank holding it */
} ref_interval;

/* Is a before b in the rule's order? */
int ref_interval_before(IceTEnum color_format, const ref_interval *a,
                        const ref_interval *b);
/* Sorts n fragments into the rule's order (stable). */
void ref_sort_intervals(IceTEnum color_format, ref_interval *f, int n);
/* Colour of n fragments over bg: sorted by the rule, then blended front
 * to back in double (acc += T*c, T *= 1 - alpha; then acc += T*bg).  f is
 * not changed. */
void ref_blend_intervals(IceTEnum color_format, const ref_interval *f,
                         int n, const double bg[4], double out[4]);
/* How many fragments remain when every two consecutive ones (rule's
 * order) that meet (a.back == b.front) are joined: the fewest the last
 * stage of early blending can see. */
int ref_interval_chains(IceTEnum color_format, const ref_interval *f,
                        int n);
/* Whether two consecutive fragments (rule's order) of different ranks
 * meet. */
int ref_intervals_meet_across(IceTEnum color_format, const ref_interval *f,
                              int n);
/* Valid early-blending input: every fragment 0 <= front < back <= 1 (no
 * NaN, no zero length) and, in the rule's order, every front at or behind
 * the previous back (so no overlap, within a rank or across ranks). */
int ref_intervals_valid(IceTEnum color_format, const ref_interval *f,
                        int n);
/* Whether some meeting pair of the pixel is joined before the last merge
 * whatever the strategy: the last stage either blends a fully merged list
 * or merges two lists, each of a group of ranks, that together hold the
 * pixel.  Joins all wait for that last merge only if the ranks split into
 * two groups such that every meeting pair has one fragment in each; so
 * this is 1 iff the graph with the ranks as vertices and an edge for every
 * meeting pair is not bipartite: a rank's own fragments meet (a loop,
 * joined by the encoder) or the meetings close an odd cycle of ranks (0,
 * 1, 2, 0).  Valid input (no zero lengths) assumed: then only fragments
 * consecutive in the rule's order meet. */
int ref_intervals_join_forced(IceTEnum color_format, const ref_interval *f,
                              int n);

/* A random "decomposition-like" pixel: a depth range cut into consecutive
 * intervals [z0,z1], [z1,z2], ... of nonzero length sharing their float
 * end points, with some gaps, each given to a random rank that still has
 * room (rank r holds at most max_layers[r]).  Never a zero-length
 * interval: that is invalid input (doc/layered.md, "Early blending"). */
typedef struct {
    IceTEnum color_format;   /* RGBA_UBYTE (k/255) or RGBA_FLOAT */
    int num_ranks;
    const int *max_layers;   /* num_ranks entries, each >= 0 */
    int max_intervals;       /* a pixel has 0..max_intervals */
    double density;          /* probability a pixel has any */
    double gap;              /* probability of a gap before an interval */
    int alternate;           /* consecutive intervals on different ranks
                                whenever a different one has room, else a
                                gap between them (a rank's own never
                                meet) */
} ref_interval_spec;

/* Fills out (room for spec->max_intervals) in front order; returns the
 * count.  Depths lie in [0, 1] (the first front is -0 now and then),
 * front < back always (ref_intervals_valid holds);
 * colours are premultiplied with alpha > 0 and exact in the format. */
int ref_random_intervals(th_rng *rng, const ref_interval_spec *spec,
                         ref_interval *out);
/* Writes one pixel's num_layers slots of rank `rank`: its fragments of f
 * in the order given, then empty slots (alpha 0; with `garbage` the other
 * channels nonzero and both depths NaN, else zero colour and depths 1).
 * color: num_layers raw colours; depth: 2*num_layers floats.  Returns the
 * rank's count (-1 if more than num_layers: nothing written then). */
int ref_export_intervals(IceTEnum color_format, const ref_interval *f,
                         int n, int rank, int num_layers, int garbage,
                         void *color, float *depth);

#endif /* ICET_TEST_REFERENCE_H */
