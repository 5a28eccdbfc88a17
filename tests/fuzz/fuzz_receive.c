/* fuzz_receive.c - libFuzzer target for the receive path: bytes as they
 * would arrive from a peer are unpackaged and then walked by everything
 * that walks a received sparse image (decompress, split, copy, interlace,
 * compressed-compressed composite, layered merge and blend), through a
 * one-rank MPI communicator.  Nothing may crash, read or write out of
 * bounds or hang; errors are expected and ignored.
 *
 * An input is one selector byte (composite mode, colour format,
 * whether the receive knows the message length, and bit 0x10: unpackaged
 * for a merge and only merged) and then the message.
 * With ICET_FUZZ_SEEDS=DIR in the environment the program writes a seed
 * corpus of valid messages (classic and layered, every mode) into DIR and
 * exits: the tests make the corpus themselves (tests/fuzz/run.cmake). */

#include <IceT.h>
#include <IceTDevImage.h>
#include <IceTDevState.h>
#include <IceTMPI.h>

#include "layered_private.h"

#include <mpi.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The largest image an input may claim: keeps every run fast. */
#define FUZZ_MAX_PIXELS 4096

static IceTCommunicator fuzz_comm;
static IceTContext fuzz_context;

typedef struct {
    IceTEnum mode;
    IceTEnum color;
    IceTEnum depth;
} FuzzFormats;

static const FuzzFormats fuzz_formats[] = {
    { ICET_COMPOSITE_MODE_BLEND,    ICET_IMAGE_COLOR_RGBA_UBYTE,
      ICET_IMAGE_DEPTH_NONE },
    { ICET_COMPOSITE_MODE_BLEND,    ICET_IMAGE_COLOR_RGBA_FLOAT,
      ICET_IMAGE_DEPTH_NONE },
    { ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_UBYTE,
      ICET_IMAGE_DEPTH_FLOAT },
    { ICET_COMPOSITE_MODE_Z_BUFFER, ICET_IMAGE_COLOR_RGBA_FLOAT,
      ICET_IMAGE_DEPTH_FLOAT },
    /* Layered images: BLEND with float depth. */
    { ICET_COMPOSITE_MODE_BLEND,    ICET_IMAGE_COLOR_RGBA_UBYTE,
      ICET_IMAGE_DEPTH_FLOAT },
    { ICET_COMPOSITE_MODE_BLEND,    ICET_IMAGE_COLOR_RGBA_FLOAT,
      ICET_IMAGE_DEPTH_FLOAT },
};
#define FUZZ_NUM_FORMATS ((int)(sizeof(fuzz_formats)/sizeof(fuzz_formats[0])))

static void set_formats(int which)
{
    const FuzzFormats *f = &fuzz_formats[which % FUZZ_NUM_FORMATS];
    icetCompositeMode(f->mode);
    icetSetColorFormat(f->color);
    icetSetDepthFormat(f->depth);
}

/* Everything that walks a received image, on image (valid as far as its
 * unpackage could tell). */
static void walk_all(IceTSparseImage image)
{
    const IceTSizeType n = icetSparseImageGetNumPixels(image);
    const IceTSizeType w = icetSparseImageGetWidth(image);
    const IceTSizeType h = icetSparseImageGetHeight(image);
    IceTSparseImage parts[3], copy, interlaced, merged;
    IceTSizeType offsets[3];
    IceTImage full;

    if (n <= 0 || n > FUZZ_MAX_PIXELS) return;
    full = icetGetStateBufferImage(ICET_STRATEGY_BUFFER_0, w, h);
    if (!icetImageIsNull(full)) icetDecompressImage(image, full);

    icetSparseImageSplitAlloc(image, 0, 3, 3, ICET_STRATEGY_BUFFER_1, parts,
                              offsets);
    icetGetError();
    if (n >= 2) {
        copy = icetSparseImageIsLayered(image)
            ? icetGetStateBufferSparseLayeredImage(ICET_STRATEGY_BUFFER_2,
                                                   n - 1, 1,
                                                   ICET_LAYER_COUNT_MAX)
            : icetGetStateBufferSparseImage(ICET_STRATEGY_BUFFER_2, n - 1, 1);
        if (!icetSparseImageIsNull(copy)) {
            icetSparseImageCopyPixels(image, 1, n - 1, copy);
        }
    }
    interlaced = icetSparseImageInterlaceAlloc(image, 4,
                                               ICET_STRATEGY_BUFFER_3,
                                               ICET_STRATEGY_BUFFER_4);
    (void)interlaced;

    if (icetSparseImageIsLayered(image)) {
        merged = icetCompressedCompressedCompositeAlloc(image, image,
                                                        ICET_STRATEGY_BUFFER_5);
        if (!icetSparseImageIsNull(merged)) {
            icetSparseLayeredBlend(merged, ICET_STRATEGY_BUFFER_6);
        }
        icetLayeredSetOverflowCheck(ICET_FALSE);
        icetSparseLayeredMergeBlendAlloc(image, image,
                                         ICET_STRATEGY_BUFFER_7, ICET_TRUE,
                                         ICET_TRUE);
        icetCompressedCompressedCompositeAlloc(image, image,
                                               ICET_STRATEGY_BUFFER_8);
        icetLayeredSetOverflowCheck(ICET_TRUE);
        icetSparseLayeredBlend(image, ICET_STRATEGY_BUFFER_9);
    } else {
        merged = icetGetStateBufferSparseImage(ICET_STRATEGY_BUFFER_5, w, h);
        if (!icetSparseImageIsNull(merged)) {
            icetCompressedCompressedComposite(image, image, merged);
            if (!icetImageIsNull(full)) icetDecompressImage(merged, full);
        }
    }
    icetGetError();
}

/* An image unpackaged for a merge (icetSparseImageUnpackageForMerge):
 * nothing walked its counts, so only the merges may read it, and they
 * must check each run as they load it. */
static void merge_only(IceTSparseImage image)
{
    IceTSparseImage merged;
    merged = icetCompressedCompressedCompositeAlloc(image, image,
                                                    ICET_STRATEGY_BUFFER_5);
    if (!icetSparseImageIsNull(merged)) {
        icetSparseLayeredBlend(merged, ICET_STRATEGY_BUFFER_6);
    }
    icetLayeredSetOverflowCheck(ICET_FALSE);
    icetSparseLayeredMergeBlendAlloc(image, image, ICET_STRATEGY_BUFFER_7,
                                     ICET_TRUE, ICET_TRUE);
    icetLayeredSetOverflowCheck(ICET_TRUE);
    icetGetError();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    IceTByte *message;
    IceTSparseImage image;
    size_t length;
    if (size < 1 || size > (1u << 20)) return 0;
    set_formats(data[0] & 0x7);
    length = size - 1;
    /* Exactly the message's bytes, 8-aligned like a receive buffer, so
     * that a read past them is seen. */
    message = malloc(length > 0 ? length : 1);
    if (message == NULL) return 0;
    memcpy(message, data + 1, length);
    if (length >= 28 && (data[0] & 0x10)) {
        image = icetSparseImageUnpackageForMerge(message,
                                                 (IceTSizeType)length);
        icetGetError();
        if (!icetSparseImageIsNull(image)
            && icetSparseImageIsLayered(image)) {
            merge_only(image);
        }
    } else if (length >= 28) {
        if (data[0] & 0x8) {
            image = icetSparseImageUnpackageReceived(message,
                                                     (IceTSizeType)length);
        } else {
            /* The public call walks every run first: it trusts the
             * header's length, so it only gets messages that have it. */
            IceTInt used;
            memcpy(&used, message + 24, sizeof(used));
            image = used >= 28 && (size_t)used <= length
                ? icetSparseImageUnpackageFromReceive(message)
                : icetSparseImageNull();
        }
        icetGetError();
        if (!icetSparseImageIsNull(image)) walk_all(image);
    }
    icetGetError();
    free(message);
    return 0;
}

/* ---- The seed corpus ---------------------------------------------------- */

static unsigned fuzz_rand(unsigned *s)
{
    *s = *s*1103515245u + 12345u;
    return (*s >> 16) & 0x7FFF;
}

static void write_seed(const char *dir, int index, int selector,
                       IceTSparseImage image)
{
    char path[4096];
    IceTVoid *bytes;
    IceTSizeType size;
    FILE *f;
    unsigned char s = (unsigned char)selector;
    icetSparseImagePackageForSend(image, &bytes, &size);
    if (bytes == NULL) return;
    snprintf(path, sizeof(path), "%s/seed-%02d", dir, index);
    f = fopen(path, "wb");
    if (f == NULL) return;
    fwrite(&s, 1, 1, f);
    fwrite(bytes, 1, (size_t)size, f);
    fclose(f);
}

static void write_seeds(const char *dir)
{
    enum { SW = 9, SH = 5, SL = 3 };
    static float colorf[SW*SH*SL*4];
    static unsigned char colorb[SW*SH*SL*4];
    static float depth[SW*SH*SL];
    unsigned seed = 7;
    int which, index = 0, p, l;
    for (which = 0; which < FUZZ_NUM_FORMATS; which++) {
        const int layered = which >= 4;
        const int layers = layered ? SL : 1;
        IceTImage source;
        IceTSparseImage sparse;
        set_formats(which);
        for (p = 0; p < SW*SH; p++) {
            const int count = (int)(fuzz_rand(&seed) % (unsigned)(layers + 1));
            for (l = 0; l < layers; l++) {
                const int e = p*layers + l;
                const int on = l < count;
                colorb[4*e + 0] = (unsigned char)(fuzz_rand(&seed) & 0x7F);
                colorb[4*e + 1] = 0;
                colorb[4*e + 2] = 0;
                colorb[4*e + 3] = (unsigned char)(on ? 128 : 0);
                colorf[4*e + 0] = on ? 0.25f : 0.0f;
                colorf[4*e + 1] = 0.0f;
                colorf[4*e + 2] = 0.0f;
                colorf[4*e + 3] = on ? 0.5f : 0.0f;
                depth[e] = on ? 0.1f + 0.2f*(float)l : 1.0f;
            }
        }
        if (layered) {
            source = icetGetStatePointerLayeredImage(
                ICET_STRATEGY_BUFFER_0, SW, SH, (IceTLayerCount)layers,
                fuzz_formats[which].color == ICET_IMAGE_COLOR_RGBA_UBYTE
                    ? (const void *)colorb : (const void *)colorf,
                depth);
            sparse = icetGetStateBufferSparseLayeredImage(
                ICET_STRATEGY_BUFFER_1, SW, SH, (IceTLayerCount)layers);
        } else {
            source = icetGetStatePointerImage(
                ICET_STRATEGY_BUFFER_0, SW, SH,
                fuzz_formats[which].color == ICET_IMAGE_COLOR_RGBA_UBYTE
                    ? (const void *)colorb : (const void *)colorf,
                fuzz_formats[which].depth == ICET_IMAGE_DEPTH_FLOAT
                    ? depth : NULL);
            sparse = icetGetStateBufferSparseImage(ICET_STRATEGY_BUFFER_1,
                                                   SW, SH);
        }
        icetCompressImage(source, sparse);
        icetGetError();
        write_seed(dir, index++, which, sparse);
        write_seed(dir, index++, which | 0x8, sparse);
        if (layered) write_seed(dir, index++, which | 0x18, sparse);
    }
}

/* libFuzzer ends with exit(): MPI must be finalized, or the launcher
 * calls the run a failure. */
static void fuzz_finalize(void)
{
    icetDestroyContext(fuzz_context);
    icetDestroyMPICommunicator(fuzz_comm);
    MPI_Finalize();
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *seeds = getenv("ICET_FUZZ_SEEDS");
    MPI_Init(argc, argv);
    fuzz_comm = icetCreateMPICommunicator(MPI_COMM_WORLD);
    fuzz_context = icetCreateContext(fuzz_comm);
    icetDiagnostics(ICET_DIAG_OFF);
    atexit(fuzz_finalize);
    if (seeds != NULL) {
        write_seeds(seeds);
        exit(0);
    }
    return 0;
}
