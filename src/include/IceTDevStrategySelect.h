/* IceTDevStrategySelect.h - choosing and running the compositing
 * strategies: the multi-tile ones (ICET_STRATEGY_*) that a frame runs, and
 * the single-image ones (ICET_SINGLE_IMAGE_STRATEGY_*) they build on.
 *
 * A single-image strategy composites one image spread over a group of
 * ranks.  compose_group lists group_size ranks of the context's
 * communicator in visibility order, front-most first (it matters in BLEND
 * mode; in Z_BUFFER mode the strictly nearer depth wins and equal depths
 * keep the front-most member's pixel, so every strategy gives the same
 * image).  Every member calls with a sparse image of the same width and
 * height.  Afterwards each member holds in *result_image a piece of the
 * composite starting at pixel *piece_offset of the image, possibly of 0
 * pixels; the pieces of all members tile the image exactly.  image_dest
 * (a position in compose_group) is where the caller will collect the
 * pieces; the tree strategy leaves the whole image there.
 *
 * The input must not live in an ICET_SI_STRATEGY_BUFFER_* (the
 * strategies' scratch).  The result lives in those buffers (or is
 * input_image itself) and stays valid until the next strategy runs.
 */

#ifndef ICET_DEV_STRATEGY_SELECT_H
#define ICET_DEV_STRATEGY_SELECT_H

#include <IceT.h>
#include <IceTDevImage.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ICET_STRATEGY before icetStrategy is called (no default strategy). */
#define ICET_STRATEGY_UNDEFINED ((IceTEnum)0xFFFFFFFF)

/* ---- Multi-tile strategies -------------------------------------------- */

/* True for the five ICET_STRATEGY_* values (all are implemented). */
ICET_STRATEGY_EXPORT IceTBoolean icetStrategyValid(IceTEnum strategy);
/* "Direct", "Sequential", "Split", "Reduce", "Virtual Tree"; "<Invalid>"
 * with an ICET_INVALID_ENUM error for anything else. */
ICET_STRATEGY_EXPORT const char *icetStrategyNameFromEnum(IceTEnum strategy);
/* Whether the strategy honours ICET_ORDERED_COMPOSITE. */
ICET_STRATEGY_EXPORT IceTBoolean icetStrategySupportsOrdering(
                                                IceTEnum strategy);
/* Runs the strategy for the current frame (collective) and returns the
 * image of the tile this rank displays, or the null image.  Anything but
 * an ICET_STRATEGY_* value raises ICET_INVALID_ENUM and gives the null
 * image. */
ICET_STRATEGY_EXPORT IceTImage icetInvokeStrategy(IceTEnum strategy);

/* ---- Single-image strategies ------------------------------------------ */

ICET_STRATEGY_EXPORT IceTBoolean icetSingleImageStrategyValid(
                                                IceTEnum strategy);
/* "Automatic", "Binary Swap", "Binary Tree", "Radix-k", "Radix-kr",
 * "Folded Binary Swap"; "<Invalid>" (and an ICET_INVALID_ENUM error) for
 * anything else. */
ICET_STRATEGY_EXPORT const char *icetSingleImageStrategyNameFromEnum(
                                                IceTEnum strategy);
/* Collective over compose_group.  Bad arguments raise ICET_INVALID_ENUM
 * (strategy) or ICET_INVALID_VALUE and give the null image at offset 0. */
ICET_STRATEGY_EXPORT void icetInvokeSingleImageStrategy(
                                                IceTEnum strategy,
                                                const IceTInt *compose_group,
                                                IceTInt group_size,
                                                IceTInt image_dest,
                                                IceTSparseImage input_image,
                                                IceTSparseImage *result_image,
                                                IceTSizeType *piece_offset);

/* Layered images (doc/layered.md): whether a strategy composites them.
 * An undefined strategy raises ICET_INVALID_ENUM and gives FALSE. */
ICET_STRATEGY_EXPORT IceTBoolean icetStrategySupportsLayeredImages(
                                                IceTEnum strategy);
ICET_STRATEGY_EXPORT IceTBoolean icetSingleImageStrategySupportsLayeredImages(
                                                IceTEnum strategy);

#ifdef __cplusplus
}
#endif

#endif /* ICET_DEV_STRATEGY_SELECT_H */
