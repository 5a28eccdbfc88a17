/* IceT.h - the public interface of layered IceT.
 *
 * An IceT-compatible sort-last parallel image compositing library.  The
 * interface is a small state machine: a context holds all state, icetGet*
 * reads it, icetEnable/icetDisable toggle flags, and every name is an
 * IceTEnum.  Applications include this header (and IceTMPI.h for the MPI
 * communicator) and nothing else.
 *
 * Copyright (c) 2026 the layered IceT authors.  BSD 3-Clause License, see
 * LICENSE.
 */

#ifndef ICET_H
#define ICET_H

#include <IceTConfig.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Basic types: fixed widths come from IceTConfig.h. */
typedef IceTUnsignedInt32       IceTEnum;
typedef IceTUnsignedInt32       IceTBitField;
typedef IceTFloat64             IceTDouble;
typedef IceTFloat32             IceTFloat;
typedef IceTInt32               IceTInt;
typedef IceTUnsignedInt32       IceTUInt;
typedef IceTInt16               IceTShort;
typedef IceTUnsignedInt16       IceTUShort;
typedef IceTInt8                IceTByte;
typedef IceTUnsignedInt8        IceTUByte;
typedef IceTUnsignedInt8        IceTBoolean;
typedef void                    IceTVoid;
/* Sizes and pixel counts are signed 32-bit, as upstream, on every platform. */
typedef IceTInt32               IceTSizeType;

struct IceTContextStruct;
typedef struct IceTContextStruct *IceTContext;

/* A request handle of a non-blocking communication.  The communicator that
 * made it owns internals. */
typedef struct IceTCommRequestStruct {
    IceTEnum magic_number;
    IceTVoid *internals;
} *IceTCommRequest;
#define ICET_COMM_REQUEST_NULL ((IceTCommRequest)NULL)

/* What a probe learns of a message that has arrived: sender, tag and
 * element count (layered extension; the communicator struct below is
 * unchanged, see icetCommProbe in IceTDevCommunication.h). */
typedef struct {
    int src;
    int tag;
    int count;
} IceTCommRecvInfo;

/* The communicator: a table of operations and the implementation's data.
 * The member order is upstream's, so communicators written for IceT 2.2
 * (VTK, ParaView) work unchanged.  Counts are in elements of `datatype`. */
struct IceTCommunicatorStruct {
    struct IceTCommunicatorStruct *
         (*Duplicate)(struct IceTCommunicatorStruct *self);
    void (*Destroy)(struct IceTCommunicatorStruct *self);
    struct IceTCommunicatorStruct *
         (*Subset)(struct IceTCommunicatorStruct *self,
                   int count,
                   const IceTInt32 *ranks);
    void (*Barrier)(struct IceTCommunicatorStruct *self);
    void (*Send)(struct IceTCommunicatorStruct *self,
                 const void *buf,
                 int count,
                 IceTEnum datatype,
                 int dest,
                 int tag);
    void (*Recv)(struct IceTCommunicatorStruct *self,
                 void *buf,
                 int count,
                 IceTEnum datatype,
                 int src,
                 int tag);
    void (*Sendrecv)(struct IceTCommunicatorStruct *self,
                     const void *sendbuf,
                     int sendcount,
                     IceTEnum sendtype,
                     int dest,
                     int sendtag,
                     void *recvbuf,
                     int recvcount,
                     IceTEnum recvtype,
                     int src,
                     int recvtag);
    void (*Gather)(struct IceTCommunicatorStruct *self,
                   const void *sendbuf,
                   int sendcount,
                   IceTEnum datatype,
                   void *recvbuf,
                   int root);
    void (*Gatherv)(struct IceTCommunicatorStruct *self,
                    const void *sendbuf,
                    int sendcount,
                    IceTEnum datatype,
                    void *recvbuf,
                    const int *recvcounts,
                    const int *recvoffsets,
                    int root);
    void (*Allgather)(struct IceTCommunicatorStruct *self,
                      const void *sendbuf,
                      int sendcount,
                      IceTEnum datatype,
                      void *recvbuf);
    void (*Alltoall)(struct IceTCommunicatorStruct *self,
                     const void *sendbuf,
                     int sendcount,
                     IceTEnum datatype,
                     void *recvbuf);
    IceTCommRequest (*Isend)(struct IceTCommunicatorStruct *self,
                             const void *buf,
                             int count,
                             IceTEnum datatype,
                             int dest,
                             int tag);
    IceTCommRequest (*Irecv)(struct IceTCommunicatorStruct *self,
                             void *buf,
                             int count,
                             IceTEnum datatype,
                             int src,
                             int tag);
    void (*Wait)(struct IceTCommunicatorStruct *self,
                 IceTCommRequest *request);
    int  (*Waitany)(struct IceTCommunicatorStruct *self,
                    int count,
                    IceTCommRequest *array_of_requests);
    int  (*Comm_size)(struct IceTCommunicatorStruct *self);
    int  (*Comm_rank)(struct IceTCommunicatorStruct *self);
    void *data;
};
typedef struct IceTCommunicatorStruct *IceTCommunicator;
#define ICET_COMM_NULL ((IceTCommunicator)NULL)

/* An image handle, passed by value.  A NULL member is the null image. */
typedef struct { IceTVoid *opaque_internals; } IceTImage;

/* Renders into `result`; only `readback_viewport` (x, y, w, h) of it must
 * be filled. */
typedef void (*IceTDrawCallbackType)(const IceTDouble *projection_matrix,
                                     const IceTDouble *modelview_matrix,
                                     const IceTFloat *background_color,
                                     const IceTInt *readback_viewport,
                                     IceTImage result);

/* Layered extension (doc/layered.md): renders the window of the frame and
 * returns its layer count L, pointing *color_buffer and *depth_buffer at
 * buffers it owns until the frame ends.  They cover the render size
 * (readback_viewport lies within it), pixel p's layer l at element
 * p*L + l, as for icetCompositeLayeredImage; L 0 may leave them NULL. */
typedef IceTInt (*IceTLayeredDrawCallbackType)(
                                    const IceTDouble *projection_matrix,
                                    const IceTDouble *modelview_matrix,
                                    const IceTInt *readback_viewport,
                                    const IceTVoid **color_buffer,
                                    const IceTVoid **depth_buffer);

/* Data types (IceTEnum names for the arithmetic types) */
#define ICET_BOOLEAN                                  ((IceTEnum)0x8000)
#define ICET_BYTE                                     ((IceTEnum)0x8001)
#define ICET_SHORT                                    ((IceTEnum)0x8002)
#define ICET_INT                                      ((IceTEnum)0x8003)
#define ICET_FLOAT                                    ((IceTEnum)0x8004)
#define ICET_DOUBLE                                   ((IceTEnum)0x8005)
#define ICET_SIZE_TYPE                                ((IceTEnum)0x8003)
#define ICET_POINTER                                  ((IceTEnum)0x8008)
#define ICET_VOID                                     ((IceTEnum)0x800F)
#define ICET_NULL                                     ((IceTEnum)0x0000)

/* Boolean values */
#define ICET_FALSE                                    0
#define ICET_TRUE                                     1

/* Colour formats of images */
#define ICET_IMAGE_COLOR_RGBA_UBYTE                   ((IceTEnum)0xC001)
#define ICET_IMAGE_COLOR_RGBA_FLOAT                   ((IceTEnum)0xC002)
#define ICET_IMAGE_COLOR_RGB_FLOAT                    ((IceTEnum)0xC003)
#define ICET_IMAGE_COLOR_NONE                         ((IceTEnum)0xC000)

/* Depth formats of images */
#define ICET_IMAGE_DEPTH_FLOAT                        ((IceTEnum)0xD001)
#define ICET_IMAGE_DEPTH_NONE                         ((IceTEnum)0xD000)
/* Layered extension (doc/layered.md, "Early blending"): each fragment has
 * two floats, the depth where its ray enters the fragment's piece of the
 * volume and where it leaves it (front <= back); element p*L + l of the
 * depth buffer is the pair {front, back}.  Fragments that meet exactly are
 * blended while compositing.  Layered images only: a classic image made
 * from this state has DEPTH_FLOAT (a pixel's front depth). */
#define ICET_IMAGE_DEPTH_FLOAT_INTERVAL               ((IceTEnum)0xD0F2)

/* Multi-tile strategies */
#define ICET_STRATEGY_DIRECT                          ((IceTEnum)0x6001)
#define ICET_STRATEGY_SEQUENTIAL                      ((IceTEnum)0x6002)
#define ICET_STRATEGY_SPLIT                           ((IceTEnum)0x6003)
#define ICET_STRATEGY_REDUCE                          ((IceTEnum)0x6004)
#define ICET_STRATEGY_VTREE                           ((IceTEnum)0x6005)

/* Single-image strategies */
#define ICET_SINGLE_IMAGE_STRATEGY_AUTOMATIC          ((IceTEnum)0x7001)
#define ICET_SINGLE_IMAGE_STRATEGY_BSWAP              ((IceTEnum)0x7002)
#define ICET_SINGLE_IMAGE_STRATEGY_TREE               ((IceTEnum)0x7003)
#define ICET_SINGLE_IMAGE_STRATEGY_RADIXK             ((IceTEnum)0x7004)
#define ICET_SINGLE_IMAGE_STRATEGY_RADIXKR            ((IceTEnum)0x7005)
#define ICET_SINGLE_IMAGE_STRATEGY_BSWAP_FOLDING      ((IceTEnum)0x7006)

/* Composite modes */
#define ICET_COMPOSITE_MODE_Z_BUFFER                  ((IceTEnum)0x0301)
#define ICET_COMPOSITE_MODE_BLEND                     ((IceTEnum)0x0302)

/* Diagnostic levels (bit field) */
#define ICET_DIAG_OFF                                 ((IceTEnum)0x0000)
#define ICET_DIAG_ERRORS                              ((IceTEnum)0x0001)
#define ICET_DIAG_WARNINGS                            ((IceTEnum)0x0003)
#define ICET_DIAG_DEBUG                               ((IceTEnum)0x0007)
#define ICET_DIAG_ROOT_NODE                           ((IceTEnum)0x0000)
#define ICET_DIAG_ALL_NODES                           ((IceTEnum)0x0100)
#define ICET_DIAG_FULL                                ((IceTEnum)0xFFFF)

/* State ranges */
#define ICET_STATE_ENGINE_START                       ((IceTEnum)0x0000)

/* Engine state */
#define ICET_DIAGNOSTIC_LEVEL                         ((IceTEnum)0x0001)
#define ICET_RANK                                     ((IceTEnum)0x0002)
#define ICET_NUM_PROCESSES                            ((IceTEnum)0x0003)
#define ICET_BACKGROUND_COLOR                         ((IceTEnum)0x0005)
#define ICET_BACKGROUND_COLOR_WORD                    ((IceTEnum)0x0006)
#define ICET_PHYSICAL_RENDER_WIDTH                    ((IceTEnum)0x0007)
#define ICET_PHYSICAL_RENDER_HEIGHT                   ((IceTEnum)0x0008)
#define ICET_COLOR_FORMAT                             ((IceTEnum)0x0009)
#define ICET_DEPTH_FORMAT                             ((IceTEnum)0x000A)
#define ICET_NUM_TILES                                ((IceTEnum)0x0010)
#define ICET_TILE_VIEWPORTS                           ((IceTEnum)0x0011)
#define ICET_GLOBAL_VIEWPORT                          ((IceTEnum)0x0012)
#define ICET_TILE_MAX_WIDTH                           ((IceTEnum)0x0013)
#define ICET_TILE_MAX_HEIGHT                          ((IceTEnum)0x0014)
#define ICET_DISPLAY_NODES                            ((IceTEnum)0x001A)
#define ICET_TILE_DISPLAYED                           ((IceTEnum)0x001B)
#define ICET_GEOMETRY_BOUNDS                          ((IceTEnum)0x0022)
#define ICET_NUM_BOUNDING_VERTS                       ((IceTEnum)0x0023)
#define ICET_STRATEGY                                 ((IceTEnum)0x0024)
#define ICET_SINGLE_IMAGE_STRATEGY                    ((IceTEnum)0x0025)
#define ICET_COMPOSITE_MODE                           ((IceTEnum)0x0028)
#define ICET_COMPOSITE_ORDER                          ((IceTEnum)0x0029)
#define ICET_PROCESS_ORDERS                           ((IceTEnum)0x002A)
#define ICET_STRATEGY_SUPPORTS_ORDERING               ((IceTEnum)0x002B)
#define ICET_DATA_REPLICATION_GROUP                   ((IceTEnum)0x002C)
#define ICET_DATA_REPLICATION_GROUP_SIZE              ((IceTEnum)0x002D)
#define ICET_FRAME_COUNT                              ((IceTEnum)0x002E)
#define ICET_MAGIC_K                                  ((IceTEnum)0x0040)
#define ICET_MAX_IMAGE_SPLIT                          ((IceTEnum)0x0041)
#define ICET_DRAW_FUNCTION                            ((IceTEnum)0x0060)
#define ICET_RENDER_LAYER_DESTRUCTOR                  ((IceTEnum)0x0061)
#define ICET_RENDER_LAYER_HOLDS_BUFFER                ((IceTEnum)0x0062)
#define ICET_GET_RENDERED_BUFFER_IMAGE                ((IceTEnum)0x0063)
#define ICET_GET_COMPRESSED_RENDERED_BUFFER_IMAGE     ((IceTEnum)0x0064)
/* Layered extension: the IceTLayeredDrawCallbackType of icetDrawFrame. */
#define ICET_LAYERED_DRAW_FUNCTION                    ((IceTEnum)0x0065)

/* State ranges */
#define ICET_STATE_FRAME_START                        ((IceTEnum)0x0080)

/* Per-frame state */
#define ICET_IS_DRAWING_FRAME                         ((IceTEnum)0x0080)
#define ICET_PROJECTION_MATRIX                        ((IceTEnum)0x0081)
#define ICET_MODELVIEW_MATRIX                         ((IceTEnum)0x0082)
#define ICET_CONTAINED_VIEWPORT                       ((IceTEnum)0x0083)
#define ICET_NEAR_DEPTH                               ((IceTEnum)0x0084)
#define ICET_FAR_DEPTH                                ((IceTEnum)0x0085)
#define ICET_NUM_CONTAINED_TILES                      ((IceTEnum)0x0086)
#define ICET_CONTAINED_TILES_LIST                     ((IceTEnum)0x0087)
#define ICET_CONTAINED_TILES_MASK                     ((IceTEnum)0x0088)
#define ICET_ALL_CONTAINED_TILES_MASKS                ((IceTEnum)0x0089)
#define ICET_TILE_CONTRIB_COUNTS                      ((IceTEnum)0x008A)
#define ICET_TOTAL_IMAGE_COUNT                        ((IceTEnum)0x008B)
#define ICET_NEED_BACKGROUND_CORRECTION               ((IceTEnum)0x008C)
#define ICET_TRUE_BACKGROUND_COLOR                    ((IceTEnum)0x008D)
#define ICET_TRUE_BACKGROUND_COLOR_WORD               ((IceTEnum)0x008E)
#define ICET_VALID_PIXELS_TILE                        ((IceTEnum)0x0098)
#define ICET_VALID_PIXELS_OFFSET                      ((IceTEnum)0x0099)
#define ICET_VALID_PIXELS_NUM                         ((IceTEnum)0x009A)
#define ICET_RENDERED_VIEWPORT                        ((IceTEnum)0x00A0)
#define ICET_RENDER_BUFFER                            ((IceTEnum)0x00A1)
#define ICET_PRE_RENDERED                             ((IceTEnum)0x00A2)
#define ICET_TILE_PROJECTIONS                         ((IceTEnum)0x00A3)
#define ICET_SPARSE_TILE_BUFFER                       ((IceTEnum)0x00A4)

/* State ranges */
#define ICET_STATE_TIMING_START                       ((IceTEnum)0x00C0)

/* Timing state */
#define ICET_RENDER_TIME                              ((IceTEnum)0x00C1)
#define ICET_BUFFER_READ_TIME                         ((IceTEnum)0x00C2)
#define ICET_BUFFER_WRITE_TIME                        ((IceTEnum)0x00C3)
#define ICET_COMPRESS_TIME                            ((IceTEnum)0x00C4)
#define ICET_INTERLACE_TIME                           ((IceTEnum)0x00C5)
#define ICET_COMPARE_TIME                             ((IceTEnum)0x00C6)
#define ICET_BLEND_TIME                               ((IceTEnum)0x00C6)
#define ICET_COMPOSITE_TIME                           ((IceTEnum)0x00C7)
#define ICET_COLLECT_TIME                             ((IceTEnum)0x00C8)
#define ICET_TOTAL_DRAW_TIME                          ((IceTEnum)0x00C9)
#define ICET_BYTES_SENT                               ((IceTEnum)0x00CA)
/* Layered extension: seconds spent merging fragment lists.  They count in
 * ICET_BLEND_TIME as well (a layered frame's ICET_BLEND_TIME is its merges
 * plus its final blend), so this is the merges' share of it. */
#define ICET_LAYER_MERGE_TIME                         ((IceTEnum)0x00CB)
/* Layered extension: fragments this rank's final blends took in the last
 * frame (int; what early blending leaves for the last stage). */
#define ICET_LAYER_FRAGMENTS_BLENDED                  ((IceTEnum)0x00CC)
#define ICET_DRAW_START_TIME                          ((IceTEnum)0x00D0)
#define ICET_DRAW_TIME_ID                             ((IceTEnum)0x00D1)
#define ICET_SUBFUNC_START_TIME                       ((IceTEnum)0x00D2)
#define ICET_SUBFUNC_TIME_ID                          ((IceTEnum)0x00D3)

/* Render layer state */
#define ICET_RENDER_LAYER_ID                          ((IceTEnum)0x00FF)

/* State ranges */
#define ICET_RENDER_LAYER_STATE_START                 ((IceTEnum)0x0100)
#define ICET_RENDER_LAYER_STATE_END                   ((IceTEnum)0x0140)
#define ICET_STATE_ENABLE_START                       ((IceTEnum)0x0140)
#define ICET_STATE_ENABLE_END                         ((IceTEnum)0x0180)

/* Enable flags */
#define ICET_FLOATING_VIEWPORT                        ((IceTEnum)0x0141)
#define ICET_ORDERED_COMPOSITE                        ((IceTEnum)0x0142)
#define ICET_CORRECT_COLORED_BACKGROUND               ((IceTEnum)0x0143)
#define ICET_COMPOSITE_ONE_BUFFER                     ((IceTEnum)0x0144)
#define ICET_INTERLACE_IMAGES                         ((IceTEnum)0x0145)
#define ICET_COLLECT_IMAGES                           ((IceTEnum)0x0146)
#define ICET_RENDER_EMPTY_IMAGES                      ((IceTEnum)0x0147)

/* State ranges */
#define ICET_RENDER_LAYER_ENABLE_START                ((IceTEnum)0x0170)
#define ICET_RENDER_LAYER_ENABLE_END                  ((IceTEnum)0x0180)
#define ICET_STATE_BUFFER_START                       ((IceTEnum)0x0180)
#define ICET_STATE_BUFFER_END                         ((IceTEnum)0x0200)
#define ICET_CORE_BUFFER_START                        ((IceTEnum)0x0180)
#define ICET_CORE_BUFFER_END                          ((IceTEnum)0x0190)

/* Core scratch buffers */
#define ICET_TRANSFORMED_BOUNDS                       ((IceTEnum)0x0180)
#define ICET_CONTAINED_LIST_BUF                       ((IceTEnum)0x0181)
#define ICET_CONTAINED_MASK_BUF                       ((IceTEnum)0x0182)
#define ICET_DATA_REP_GROUP_BUF                       ((IceTEnum)0x0183)
#define ICET_COMM_COUNT_BUF                           ((IceTEnum)0x0184)
#define ICET_COMM_OFFSET_BUF                          ((IceTEnum)0x0185)
#define ICET_STRATEGY_COMMON_BUF_0                    ((IceTEnum)0x0186)
#define ICET_STRATEGY_COMMON_BUF_1                    ((IceTEnum)0x0187)
#define ICET_STRATEGY_COMMON_BUF_2                    ((IceTEnum)0x0188)

/* State ranges */
#define ICET_RENDER_LAYER_BUFFER_START                ((IceTEnum)0x0190)
#define ICET_RENDER_LAYER_BUFFER_END                  ((IceTEnum)0x01A0)
#define ICET_STRATEGY_BUFFER_START                    ((IceTEnum)0x01A0)
#define ICET_STRATEGY_BUFFER_END                      ((IceTEnum)0x01B0)
#define ICET_NUM_STRATEGY_BUFFERS                     ((IceTEnum)0x0010)

/* Strategy scratch buffers */
#define ICET_STRATEGY_BUFFER_0                        ((IceTEnum)0x01A0)
#define ICET_STRATEGY_BUFFER_1                        ((IceTEnum)0x01A1)
#define ICET_STRATEGY_BUFFER_2                        ((IceTEnum)0x01A2)
#define ICET_STRATEGY_BUFFER_3                        ((IceTEnum)0x01A3)
#define ICET_STRATEGY_BUFFER_4                        ((IceTEnum)0x01A4)
#define ICET_STRATEGY_BUFFER_5                        ((IceTEnum)0x01A5)
#define ICET_STRATEGY_BUFFER_6                        ((IceTEnum)0x01A6)
#define ICET_STRATEGY_BUFFER_7                        ((IceTEnum)0x01A7)
#define ICET_STRATEGY_BUFFER_8                        ((IceTEnum)0x01A8)
#define ICET_STRATEGY_BUFFER_9                        ((IceTEnum)0x01A9)
#define ICET_STRATEGY_BUFFER_10                       ((IceTEnum)0x01AA)
#define ICET_STRATEGY_BUFFER_11                       ((IceTEnum)0x01AB)
#define ICET_STRATEGY_BUFFER_12                       ((IceTEnum)0x01AC)
#define ICET_STRATEGY_BUFFER_13                       ((IceTEnum)0x01AD)
#define ICET_STRATEGY_BUFFER_14                       ((IceTEnum)0x01AE)
#define ICET_STRATEGY_BUFFER_15                       ((IceTEnum)0x01AF)

/* State ranges */
#define ICET_SI_STRATEGY_BUFFER_START                 ((IceTEnum)0x01B0)
#define ICET_SI_STRATEGY_BUFFER_END                   ((IceTEnum)0x01C0)
#define ICET_NUM_SI_STRATEGY_BUFFERS                  ((IceTEnum)0x10)

/* Single-image strategy scratch buffers */
#define ICET_SI_STRATEGY_BUFFER_0                     ((IceTEnum)0x01B0)
#define ICET_SI_STRATEGY_BUFFER_1                     ((IceTEnum)0x01B1)
#define ICET_SI_STRATEGY_BUFFER_2                     ((IceTEnum)0x01B2)
#define ICET_SI_STRATEGY_BUFFER_3                     ((IceTEnum)0x01B3)
#define ICET_SI_STRATEGY_BUFFER_4                     ((IceTEnum)0x01B4)
#define ICET_SI_STRATEGY_BUFFER_5                     ((IceTEnum)0x01B5)
#define ICET_SI_STRATEGY_BUFFER_6                     ((IceTEnum)0x01B6)
#define ICET_SI_STRATEGY_BUFFER_7                     ((IceTEnum)0x01B7)
#define ICET_SI_STRATEGY_BUFFER_8                     ((IceTEnum)0x01B8)
#define ICET_SI_STRATEGY_BUFFER_9                     ((IceTEnum)0x01B9)
#define ICET_SI_STRATEGY_BUFFER_10                    ((IceTEnum)0x01BA)
#define ICET_SI_STRATEGY_BUFFER_11                    ((IceTEnum)0x01BB)
#define ICET_SI_STRATEGY_BUFFER_12                    ((IceTEnum)0x01BC)
#define ICET_SI_STRATEGY_BUFFER_13                    ((IceTEnum)0x01BD)
#define ICET_SI_STRATEGY_BUFFER_14                    ((IceTEnum)0x01BE)
#define ICET_SI_STRATEGY_BUFFER_15                    ((IceTEnum)0x01BF)

/* State ranges */
#define ICET_COMMUNICATION_LAYER_START                ((IceTEnum)0x01C0)
#define ICET_COMMUNICATION_LAYER_END                  ((IceTEnum)0x01D0)
#define ICET_STATE_SIZE                               ((IceTEnum)0x0200)
#define ICET_STATE_ENGINE_END                         ((IceTEnum)0x0200)

/* Error codes */
#define ICET_NO_ERROR                                 ((IceTEnum)0x0000)
#define ICET_SANITY_CHECK_FAIL                        ((IceTEnum)0xFFFFFFFF)
#define ICET_INVALID_ENUM                             ((IceTEnum)0xFFFFFFFE)
#define ICET_BAD_CAST                                 ((IceTEnum)0xFFFFFFFD)
#define ICET_OUT_OF_MEMORY                            ((IceTEnum)0xFFFFFFFC)
#define ICET_INVALID_OPERATION                        ((IceTEnum)0xFFFFFFFB)
#define ICET_INVALID_VALUE                            ((IceTEnum)0xFFFFFFFA)

/* ------------------------------------------------------------------ */
/* Functions                                                          */
/* ------------------------------------------------------------------ */

/* Seconds since an arbitrary fixed point, for timing. */
ICET_EXPORT IceTDouble icetWallTime(void);

/* Contexts.  Creating one makes it current and duplicates `comm`, so the
 * caller may destroy its communicator right away. */
ICET_EXPORT IceTContext icetCreateContext(IceTCommunicator comm);
ICET_EXPORT void icetDestroyContext(IceTContext context);
ICET_EXPORT IceTContext icetGetContext(void);
ICET_EXPORT void icetSetContext(IceTContext context);
ICET_EXPORT void icetCopyState(IceTContext dest, const IceTContext src);

/* Formats of the images IceT creates from now on. */
ICET_EXPORT void icetSetColorFormat(IceTEnum color_format);
ICET_EXPORT void icetSetDepthFormat(IceTEnum depth_format);

/* Images. */
ICET_EXPORT IceTImage icetImageNull(void);
ICET_EXPORT IceTBoolean icetImageIsNull(const IceTImage image);
ICET_EXPORT IceTEnum icetImageGetColorFormat(const IceTImage image);
ICET_EXPORT IceTEnum icetImageGetDepthFormat(const IceTImage image);
ICET_EXPORT IceTSizeType icetImageGetWidth(const IceTImage image);
ICET_EXPORT IceTSizeType icetImageGetHeight(const IceTImage image);
ICET_EXPORT IceTSizeType icetImageGetNumPixels(const IceTImage image);
ICET_EXPORT IceTUByte *icetImageGetColorub(IceTImage image);
ICET_EXPORT IceTUInt *icetImageGetColorui(IceTImage image);
ICET_EXPORT IceTFloat *icetImageGetColorf(IceTImage image);
ICET_EXPORT IceTFloat *icetImageGetDepthf(IceTImage image);
ICET_EXPORT const IceTUByte *icetImageGetColorcub(const IceTImage image);
ICET_EXPORT const IceTUInt *icetImageGetColorcui(const IceTImage image);
ICET_EXPORT const IceTFloat *icetImageGetColorcf(const IceTImage image);
ICET_EXPORT const IceTFloat *icetImageGetDepthcf(const IceTImage image);
ICET_EXPORT void icetImageCopyColorub(const IceTImage image,
                                      IceTUByte *color_buffer,
                                      IceTEnum color_format);
ICET_EXPORT void icetImageCopyColorf(const IceTImage image,
                                     IceTFloat *color_buffer,
                                     IceTEnum color_format);
ICET_EXPORT void icetImageCopyDepthf(const IceTImage image,
                                     IceTFloat *depth_buffer,
                                     IceTEnum depth_format);

/* ICET_COMPOSITE_MODE_Z_BUFFER (default) or ICET_COMPOSITE_MODE_BLEND. */
ICET_EXPORT void icetCompositeMode(IceTEnum mode);

/* Diagnostics and errors. */
ICET_EXPORT void icetDiagnostics(IceTBitField mask);
/* Returns the stored error (or warning) code and clears it. */
ICET_EXPORT IceTEnum icetGetError(void);

/* State queries; each writes every value the variable holds. */
ICET_EXPORT void icetGetDoublev(IceTEnum pname, IceTDouble *params);
ICET_EXPORT void icetGetFloatv(IceTEnum pname, IceTFloat *params);
ICET_EXPORT void icetGetIntegerv(IceTEnum pname, IceTInt *params);
ICET_EXPORT void icetGetBooleanv(IceTEnum pname, IceTBoolean *params);
ICET_EXPORT void icetGetEnumv(IceTEnum pname, IceTEnum *params);
ICET_EXPORT void icetGetBitFieldv(IceTEnum pname, IceTBitField *bitfield);
ICET_EXPORT void icetGetPointerv(IceTEnum pname, IceTVoid **params);

ICET_EXPORT void icetEnable(IceTEnum pname);
ICET_EXPORT void icetDisable(IceTEnum pname);
ICET_EXPORT IceTBoolean icetIsEnabled(IceTEnum pname);

/* ---- Frames ------------------------------------------------------------ */

/* The display: tiles of the global logical display, each shown by one
 * rank.  icetAddTile returns the tile's index, or -1 on error. */
ICET_EXPORT void icetResetTiles(void);
ICET_EXPORT int icetAddTile(IceTInt x, IceTInt y,
                            IceTSizeType width, IceTSizeType height,
                            int display_rank);
/* Size of the image the draw callback renders into. */
ICET_EXPORT void icetPhysicalRenderSize(IceTInt width, IceTInt height);

/* Object-space points whose convex hull holds this rank's geometry, used
 * to skip tiles and pixels it cannot touch.  Without any, the geometry
 * may cover the whole display; a count below 1 clears them, whatever the
 * other arguments. */
ICET_EXPORT void icetBoundingVertices(IceTInt size, IceTEnum type,
                                      IceTSizeType stride,
                                      IceTSizeType count,
                                      const IceTVoid *pointer);
ICET_EXPORT void icetBoundingBoxd(IceTDouble x_min, IceTDouble x_max,
                                  IceTDouble y_min, IceTDouble y_max,
                                  IceTDouble z_min, IceTDouble z_max);
ICET_EXPORT void icetBoundingBoxf(IceTFloat x_min, IceTFloat x_max,
                                  IceTFloat y_min, IceTFloat y_max,
                                  IceTFloat z_min, IceTFloat z_max);

/* Strategies: ICET_STRATEGY_* for tiles (required before drawing) and
 * ICET_SINGLE_IMAGE_STRATEGY_* for compositing one image. */
ICET_EXPORT void icetStrategy(IceTEnum strategy);
ICET_EXPORT const char *icetGetStrategyName(void);
ICET_EXPORT void icetSingleImageStrategy(IceTEnum strategy);
ICET_EXPORT const char *icetGetSingleImageStrategyName(void);

/* Ranks front-most first, used when ICET_ORDERED_COMPOSITE is enabled.
 * Anything but a permutation of all ranks is refused (state unchanged). */
ICET_EXPORT void icetCompositeOrder(const IceTInt *process_ranks);

ICET_EXPORT void icetDrawCallback(IceTDrawCallbackType callback);
/* Layered extension: while set (not NULL), icetDrawFrame renders layered
 * images through this callback instead of the one above. */
ICET_EXPORT void icetLayeredDrawCallback(IceTLayeredDrawCallbackType callback);

/* Ranks holding the same geometry (this rank among them) share the
 * rendering of it.  The Color form is collective: ranks passing the same
 * colour form one group. */
ICET_EXPORT void icetDataReplicationGroup(IceTInt size,
                                          const IceTInt *processes);
ICET_EXPORT void icetDataReplicationGroupColor(IceTInt color);

/* Collective.  Renders through the draw callback and composites; returns
 * the image of the tile this rank displays (memory owned by the context,
 * valid until the next frame).  NULL matrices are the identity; a NULL
 * background is transparent black.  Z_BUFFER fills empty pixels with the
 * background; BLEND leaves them transparent black unless
 * ICET_CORRECT_COLORED_BACKGROUND is enabled, which blends the result
 * over the background. */
ICET_EXPORT IceTImage icetDrawFrame(const IceTDouble *projection_matrix,
                                    const IceTDouble *modelview_matrix,
                                    const IceTFloat *background_color);
/* Collective.  Composites images the caller rendered: buffers of the
 * global viewport's size in the current formats (NULL only for a format
 * that is NONE).  Only pixels inside valid_pixels_viewport (x, y, w, h of
 * the buffers; NULL for all) are read. */
ICET_EXPORT IceTImage icetCompositeImage(const IceTVoid *color_buffer,
                                         const IceTVoid *depth_buffer,
                                         const IceTInt *valid_pixels_viewport,
                                         const IceTDouble *projection_matrix,
                                         const IceTDouble *modelview_matrix,
                                         const IceTFloat *background_color);
/* Collective.  Composites layered images (doc/layered.md): every pixel of
 * the global viewport has num_layers fragments, pixel p's layer l at
 * element p*num_layers + l of both buffers, active fragments (alpha != 0)
 * first and front to back.  num_layers may differ per rank; 0 with NULL
 * buffers contributes nothing.  The display rank gets every fragment
 * composited with over, front-most on top, over background_color. */
ICET_EXPORT IceTImage icetCompositeLayeredImage(
                                        const IceTVoid *color_buffer,
                                        const IceTVoid *depth_buffer,
                                        IceTInt num_layers,
                                        const IceTInt *valid_pixels_viewport,
                                        const IceTDouble *projection_matrix,
                                        const IceTDouble *modelview_matrix,
                                        const IceTFloat *background_color);
/* The published fork's name for the same call. */
ICET_EXPORT IceTImage icetCompositeImageLayered(
                                        const IceTVoid *color_buffer,
                                        const IceTVoid *depth_buffer,
                                        IceTInt num_layers,
                                        const IceTInt *valid_pixels_viewport,
                                        const IceTDouble *projection_matrix,
                                        const IceTDouble *modelview_matrix,
                                        const IceTFloat *background_color);

#ifdef __cplusplus
}
#endif

#endif /* ICET_H */
