/* mainjob.c - the main job (placeholder until compositing lands): every rank
 * draws a coloured disc on a transparent background, compresses it into a
 * sparse image, and rank 0 gathers the sparse images, decompresses them and
 * writes them side by side into <out>/mainjob.png.
 *
 *   mpiexec -n 4 mainjob [-o OUTDIR] [-s SIZE]      (defaults: ./out, 160)
 *
 * Rank 0 also checks what it received: each decompressed image must equal,
 * byte for byte, the image that rank drew (redrawn locally), and each sparse
 * image must have exactly the size its run structure implies.  It prints
 * "mainjob: ok" when everything matches and exits non-zero otherwise.
 */

#define _POSIX_C_SOURCE 200809L

#include <IceT.h>
#include <IceTDevCommunication.h>
#include <IceTDevImage.h>
#include <IceTMPI.h>

#include "png_write.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define MAX_SIZE 2048

/* Premultiplied RGBA disc of rank `rank`; alpha 0 (inactive) outside. */
static void draw_disc(int rank, IceTSizeType size, IceTUByte *rgba)
{
    static const double palette[8][3] = {
        {0.90, 0.25, 0.20}, {0.20, 0.60, 0.90}, {0.30, 0.80, 0.35},
        {0.95, 0.75, 0.15}, {0.65, 0.35, 0.85}, {0.10, 0.75, 0.75},
        {0.95, 0.50, 0.70}, {0.55, 0.55, 0.55}};
    const double *colour = palette[rank % 8];
    /* Each rank's disc sits a little elsewhere, so the images differ. */
    const double cx = size*(0.40 + 0.05*(rank % 4));
    const double cy = size*(0.45 + 0.04*(rank % 3));
    const double radius = size*(0.28 + 0.03*(rank % 5));
    IceTSizeType x, y;

    for (y = 0; y < size; ++y) {
        for (x = 0; x < size; ++x) {
            IceTUByte *p = rgba + 4*((size_t)y*(size_t)size + (size_t)x);
            const double d = hypot(x + 0.5 - cx, y + 0.5 - cy);
            /* One pixel of antialiasing at the rim. */
            double alpha = radius - d + 0.5;
            alpha = alpha < 0.0 ? 0.0 : (alpha > 1.0 ? 1.0 : alpha);
            p[0] = (IceTUByte)lround(255.0*colour[0]*alpha);
            p[1] = (IceTUByte)lround(255.0*colour[1]*alpha);
            p[2] = (IceTUByte)lround(255.0*colour[2]*alpha);
            p[3] = (IceTUByte)lround(255.0*alpha);
        }
    }
}

/* Bytes of the sparse image of `rgba` in BLEND mode, colour RGBA_UBYTE, no
 * depth: a 28-byte header, then runs of (inactive, active) counts (8 bytes)
 * each followed by 4 bytes per active pixel.  Also counts active pixels. */
static long expected_sparse_bytes(const IceTUByte *rgba, long num_pixels,
                                  long *num_active)
{
    long bytes = 28, i = 0;
    *num_active = 0;
    while (i < num_pixels) {
        long active = 0;
        while (i < num_pixels && rgba[4*i + 3] == 0) ++i;
        while (i < num_pixels && rgba[4*i + 3] != 0) { ++i; ++active; }
        bytes += 8 + 4*active;
        *num_active += active;
    }
    return bytes;
}

/* mkdir -p */
static int make_directory(const char *path)
{
    char partial[4096];
    size_t i, n = strlen(path);
    if (n == 0 || n >= sizeof(partial)) {
        fprintf(stderr, "mainjob: bad output directory \"%s\"\n", path);
        return -1;
    }
    for (i = 1; i <= n; ++i) {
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

/* Side by side, straight alpha, top row first (IceT rows go bottom up). */
static void place_panel(const IceTUByte *premultiplied, IceTSizeType size,
                        int panel, int num_panels, unsigned char *canvas)
{
    const size_t canvas_width = (size_t)size*(size_t)num_panels;
    IceTSizeType x, y;
    for (y = 0; y < size; ++y) {
        const IceTUByte *src = premultiplied + 4*(size_t)y*(size_t)size;
        unsigned char *dst = canvas
            + 4*((size_t)(size - 1 - y)*canvas_width + (size_t)panel*(size_t)size);
        for (x = 0; x < size; ++x, src += 4, dst += 4) {
            const unsigned a = src[3];
            int c;
            for (c = 0; c < 3; ++c) {
                dst[c] = (unsigned char)(a ? (src[c]*255u + a/2)/a : 0);
            }
            dst[3] = (unsigned char)a;
        }
    }
}

/* Rank 0: unpack, check and draw every rank's sparse image. */
static int collect(IceTUByte *received, const IceTSizeType *sizes,
                   const IceTSizeType *offsets, int num_ranks,
                   IceTSizeType size, const char *out_dir)
{
    const long num_pixels = (long)size*size;
    IceTVoid *image_buf = malloc((size_t)icetImageBufferSize(size, size));
    IceTUByte *reference = malloc(4*(size_t)num_pixels);
    unsigned char *canvas = malloc(4*(size_t)num_pixels*(size_t)num_ranks);
    char path[4096];
    int failures = 0, r;

    if (!image_buf || !reference || !canvas) {
        fprintf(stderr, "mainjob: out of memory\n");
        free(image_buf); free(reference); free(canvas);
        return 1;
    }
    for (r = 0; r < num_ranks; ++r) {
        IceTSparseImage sparse =
            icetSparseImageUnpackageFromReceive(received + offsets[r]);
        IceTImage image = icetImageAssignBuffer(image_buf, size, size);
        long active, want_bytes;
        IceTSizeType got_bytes;

        if (icetSparseImageIsNull(sparse)) {
            fprintf(stderr, "mainjob: rank %d sent no valid sparse image\n", r);
            ++failures;
            continue;
        }
        icetDecompressImage(sparse, image);
        draw_disc(r, size, reference);
        want_bytes = expected_sparse_bytes(reference, num_pixels, &active);
        got_bytes = icetSparseImageGetCompressedBufferSize(sparse);
        printf("mainjob: rank %d: %ld of %ld pixels active, sparse image %d bytes"
               " (%.1f%% of the %d-byte image)\n", r, active, num_pixels,
               (int)got_bytes, 100.0*got_bytes/icetImageBufferSize(size, size),
               (int)icetImageBufferSize(size, size));
        if (got_bytes != want_bytes || got_bytes != sizes[r]) {
            fprintf(stderr, "mainjob: rank %d: sparse size %d, sent %d, expected %ld\n",
                    r, (int)got_bytes, (int)sizes[r], want_bytes);
            ++failures;
        }
        if (memcmp(icetImageGetColorcub(image), reference, 4*(size_t)num_pixels)) {
            fprintf(stderr, "mainjob: rank %d: decompressed image differs\n", r);
            ++failures;
        }
        place_panel(icetImageGetColorcub(image), size, r, num_ranks, canvas);
    }
    snprintf(path, sizeof(path), "%s/mainjob.png", out_dir);
    if (make_directory(out_dir) != 0
        || png_write_rgba(path, canvas, (int)size*num_ranks, (int)size) != 0) {
        ++failures;
    } else {
        printf("mainjob: wrote %s (%d x %d)\n", path, (int)size*num_ranks, (int)size);
    }
    free(image_buf); free(reference); free(canvas);
    return failures;
}

int main(int argc, char **argv)
{
    const char *out_dir = "out";
    IceTSizeType size = 160;
    int rank, num_ranks, i, failures = 0;
    IceTCommunicator world;
    IceTContext context;

    MPI_Init(&argc, &argv);
    for (i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "-o") && i + 1 < argc) {
            out_dir = argv[++i];
        } else if (!strcmp(argv[i], "-s") && i + 1 < argc) {
            size = atoi(argv[++i]);
        } else {
            fprintf(stderr, "usage: %s [-o OUTDIR] [-s SIZE]\n", argv[0]);
            MPI_Abort(MPI_COMM_WORLD, 2);
        }
    }
    if (size < 1 || size > MAX_SIZE) {
        fprintf(stderr, "mainjob: SIZE must be in 1..%d\n", MAX_SIZE);
        MPI_Abort(MPI_COMM_WORLD, 2);
    }

    world = icetCreateMPICommunicator(MPI_COMM_WORLD);
    context = icetCreateContext(world);
    icetDestroyMPICommunicator(world);
    rank = icetCommRank();
    num_ranks = icetCommSize();
    icetSetColorFormat(ICET_IMAGE_COLOR_RGBA_UBYTE);
    icetSetDepthFormat(ICET_IMAGE_DEPTH_NONE);
    icetCompositeMode(ICET_COMPOSITE_MODE_BLEND);

    {
        IceTVoid *image_buf = malloc((size_t)icetImageBufferSize(size, size));
        IceTVoid *sparse_buf = malloc((size_t)icetSparseImageBufferSize(size, size));
        /* Zeroed: only the root's counts matter, but every rank passes them. */
        IceTSizeType *sizes = calloc((size_t)num_ranks, sizeof(IceTSizeType));
        IceTSizeType *offsets = calloc((size_t)num_ranks, sizeof(IceTSizeType));
        IceTUByte *received = NULL;
        IceTImage image;
        IceTSparseImage sparse;
        IceTVoid *package;
        IceTSizeType package_size;

        if (!image_buf || !sparse_buf || !sizes || !offsets) {
            fprintf(stderr, "mainjob: out of memory\n");
            MPI_Abort(MPI_COMM_WORLD, 1);
        }
        image = icetImageAssignBuffer(image_buf, size, size);
        draw_disc(rank, size, icetImageGetColorub(image));
        sparse = icetSparseImageAssignBuffer(sparse_buf, size, size);
        icetCompressImage(image, sparse);
        icetSparseImagePackageForSend(sparse, &package, &package_size);

        icetCommGather(&package_size, 1, ICET_INT, sizes, 0);
        if (rank == 0) {
            /* 8-byte aligned slots: the receiver reads IceTInt headers. */
            IceTSizeType total = 0;
            for (i = 0; i < num_ranks; ++i) {
                offsets[i] = total;
                total += (sizes[i] + 7)/8*8;
            }
            received = malloc((size_t)total);
            if (!received) {
                fprintf(stderr, "mainjob: out of memory\n");
                MPI_Abort(MPI_COMM_WORLD, 1);
            }
        }
        icetCommGatherv(package, package_size, ICET_BYTE, received,
                        sizes, offsets, 0);
        if (rank == 0) {
            failures = collect(received, sizes, offsets, num_ranks, size, out_dir);
        }
        free(received); free(offsets); free(sizes);
        free(sparse_buf); free(image_buf);
    }

    if (icetGetError() != ICET_NO_ERROR) {
        fprintf(stderr, "mainjob: rank %d: IceT reported an error\n", rank);
        ++failures;
    }
    icetDestroyContext(context);
    if (rank == 0) {
        if (failures) {
            printf("mainjob: FAILED (%d problems)\n", failures);
        } else {
            printf("mainjob: ok\n");
        }
    }
    MPI_Finalize();
    return failures ? 1 : 0;
}
