/* exr_io.c - flat and deep scanline OpenEXR files via OpenEXRCore.
 *
 * Flat files go through the library's encode/decode pipelines (they
 * compress).  Deep files are written and read as raw uncompressed chunks:
 * per scanline a table of cumulative 32-bit sample counts, then for each
 * channel (in the file's sorted order A B G R Z, then ZBack when the file
 * has exit depths) every pixel's samples, little-endian - the on-disk
 * layout, no conversion needed on x86/ARM. */
#include "exr_io.h"

#include <openexr.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* In EXR's sorted channel order; ZBack only in deep files. */
static const char *const chan_names[6] = {"A", "B", "G", "R", "Z", "ZBack"};

static int little_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 1;
}

static int fail(exr_context_t *ctx, const char *path, const char *what,
                exr_result_t rv)
{
    fprintf(stderr, "exr_io: %s: %s (%s)\n", path, what,
            exr_get_default_error_message(rv));
    if (ctx && *ctx) exr_finish(ctx);
    return -1;
}

/* Index of a channel among A B G R Z ZBack, or -1. */
static int chan_index(const char *name)
{
    int c;
    for (c = 0; c < 6; c++)
        if (!strcmp(name, chan_names[c])) return c;
    return -1;
}

/* Our component for channel c: A B G R -> 3 2 1 0 (then Z: depth, ZBack:
 * back). */
static const int rgba_slot[4] = {3, 2, 1, 0};

static int start_part(exr_context_t *ctx, const char *path, exr_storage_t storage,
                      int width, int height, exr_compression_t comp, int nchan,
                      int *part)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_result_t rv;
    int c;
    *ctx = NULL;
    rv = exr_start_write(ctx, path, EXR_WRITE_FILE_DIRECTLY, &init);
    if (rv != EXR_ERR_SUCCESS) return fail(ctx, path, "cannot create", rv);
    rv = exr_add_part(*ctx, storage == EXR_STORAGE_DEEP_SCANLINE ? "deep" : "rgba",
                      storage, part);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_initialize_required_attr_simple(*ctx, *part, width, height, comp);
    for (c = 0; c < nchan && rv == EXR_ERR_SUCCESS; c++)
        rv = exr_add_channel(*ctx, *part, chan_names[c], EXR_PIXEL_FLOAT,
                             (c == 0 || c >= 4) ? EXR_PERCEPTUALLY_LINEAR
                                                : EXR_PERCEPTUALLY_LOGARITHMIC,
                             1, 1);
    if (rv == EXR_ERR_SUCCESS) rv = exr_write_header(*ctx);
    if (rv != EXR_ERR_SUCCESS) return fail(ctx, path, "cannot write header", rv);
    return 0;
}

int scene_exr_write_rgba(const char *path, int width, int height,
                         const float *rgba, const float *depth)
{
    exr_context_t ctx = NULL;
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    exr_result_t rv = EXR_ERR_SUCCESS;
    int part, lines, y, nchan = depth ? 5 : 4, started = 0;
    float *planes = NULL;
    if (!path || !rgba || width < 1 || height < 1 || width > 65536 || height > 65536)
        return -1;
    if (start_part(&ctx, path, EXR_STORAGE_SCANLINE, width, height,
                   EXR_COMPRESSION_ZIP, nchan, &part))
        return -1;
    rv = exr_get_scanlines_per_chunk(ctx, part, &lines);
    if (rv != EXR_ERR_SUCCESS || lines < 1) return fail(&ctx, path, "chunk size", rv);
    planes = (float *)malloc(sizeof(float) * (size_t)lines * (size_t)width * 5);
    if (!planes) return fail(&ctx, path, "out of memory", EXR_ERR_OUT_OF_MEMORY);
    for (y = 0; y < height && rv == EXR_ERR_SUCCESS; y += lines) {
        exr_chunk_info_t ci;
        int i, l, x;
        rv = exr_write_scanline_chunk_info(ctx, part, y, &ci);
        if (rv != EXR_ERR_SUCCESS) break;
        rv = started ? exr_encoding_update(ctx, part, &ci, &enc)
                     : exr_encoding_initialize(ctx, part, &ci, &enc);
        if (rv != EXR_ERR_SUCCESS) break;
        /* File row y + l is our row height-1-(y+l); planar per channel. */
        for (l = 0; l < ci.height; l++) {
            const float *src = rgba + (size_t)(height - 1 - (y + l)) * (size_t)width * 4;
            const float *zs = depth ? depth + (size_t)(height - 1 - (y + l)) * (size_t)width : NULL;
            for (x = 0; x < width; x++) {
                size_t o = (size_t)l * width + x;
                size_t plane = (size_t)lines * width;
                int c;
                for (c = 0; c < 4; c++) planes[c * plane + o] = src[x * 4 + rgba_slot[c]];
                if (zs) planes[4 * plane + o] = zs[x];
            }
        }
        for (i = 0; i < enc.channel_count; i++) {
            exr_coding_channel_info_t *ch = &enc.channels[i];
            int c = chan_index(ch->channel_name);
            if (c < 0) { rv = EXR_ERR_INVALID_ARGUMENT; break; }
            ch->user_pixel_stride = 4;
            ch->user_line_stride = 4 * width;
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_bytes_per_element = 4;
            ch->encode_from_ptr = (const uint8_t *)(planes + (size_t)c * lines * width);
        }
        if (rv != EXR_ERR_SUCCESS) break;
        if (!started) {
            rv = exr_encoding_choose_default_routines(ctx, part, &enc);
            started = 1;
            if (rv != EXR_ERR_SUCCESS) break;
        }
        rv = exr_encoding_run(ctx, part, &enc);
    }
    if (started) exr_encoding_destroy(ctx, &enc);
    free(planes);
    if (rv != EXR_ERR_SUCCESS) return fail(&ctx, path, "cannot write pixels", rv);
    rv = exr_finish(&ctx);
    return rv == EXR_ERR_SUCCESS ? 0 : -1;
}

static int open_read(exr_context_t *ctx, const char *path, exr_storage_t want,
                     int *width, int *height)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_storage_t storage;
    exr_attr_box2i_t dw;
    exr_result_t rv;
    *ctx = NULL;
    rv = exr_start_read(ctx, path, &init);
    if (rv != EXR_ERR_SUCCESS) return fail(ctx, path, "cannot open", rv);
    rv = exr_get_storage(*ctx, 0, &storage);
    if (rv == EXR_ERR_SUCCESS && storage != want) rv = EXR_ERR_INVALID_ARGUMENT;
    if (rv == EXR_ERR_SUCCESS) rv = exr_get_data_window(*ctx, 0, &dw);
    if (rv != EXR_ERR_SUCCESS) return fail(ctx, path, "unexpected kind of file", rv);
    *width = dw.max.x - dw.min.x + 1;
    *height = dw.max.y - dw.min.y + 1;
    if (*width < 1 || *height < 1 || *width > 65536 || *height > 65536)
        return fail(ctx, path, "bad data window", EXR_ERR_FILE_BAD_HEADER);
    return 0;
}

int scene_exr_read_rgba(const char *path, int *width, int *height,
                        float **rgba, float **depth)
{
    exr_context_t ctx = NULL;
    exr_decode_pipeline_t dec = EXR_DECODE_PIPELINE_INITIALIZER;
    exr_attr_box2i_t dw;
    exr_result_t rv = EXR_ERR_SUCCESS;
    int w, h, lines, y, started = 0, have_z = 0;
    float *planes = NULL, *out = NULL, *zout = NULL;
    size_t p;
    if (!path || !width || !height || !rgba) return -1;
    *rgba = NULL;
    if (depth) *depth = NULL;
    if (open_read(&ctx, path, EXR_STORAGE_SCANLINE, &w, &h)) return -1;
    exr_get_data_window(ctx, 0, &dw);
    rv = exr_get_scanlines_per_chunk(ctx, 0, &lines);
    if (rv != EXR_ERR_SUCCESS || lines < 1) return fail(&ctx, path, "chunk size", rv);
    planes = (float *)malloc(sizeof(float) * (size_t)lines * w * 5);
    out = (float *)malloc(sizeof(float) * (size_t)w * h * 4);
    zout = (float *)malloc(sizeof(float) * (size_t)w * h);
    if (!planes || !out || !zout) {
        free(planes); free(out); free(zout);
        return fail(&ctx, path, "out of memory", EXR_ERR_OUT_OF_MEMORY);
    }
    for (p = 0; p < (size_t)w * h; p++) {
        out[p * 4 + 0] = out[p * 4 + 1] = out[p * 4 + 2] = 0.0f;
        out[p * 4 + 3] = 1.0f;
        zout[p] = 1.0f;
    }
    for (y = 0; y < h && rv == EXR_ERR_SUCCESS; y += lines) {
        exr_chunk_info_t ci;
        int i, l, x, present[5] = {0, 0, 0, 0, 0};
        rv = exr_read_scanline_chunk_info(ctx, 0, dw.min.y + y, &ci);
        if (rv != EXR_ERR_SUCCESS) break;
        rv = started ? exr_decoding_update(ctx, 0, &ci, &dec)
                     : exr_decoding_initialize(ctx, 0, &ci, &dec);
        if (rv != EXR_ERR_SUCCESS) break;
        for (i = 0; i < dec.channel_count; i++) {
            exr_coding_channel_info_t *ch = &dec.channels[i];
            int c = chan_index(ch->channel_name);
            if (c < 0 || c > 4 || ch->width != w || ch->height > lines) {
                ch->decode_to_ptr = NULL;
                continue;
            }
            present[c] = 1;
            ch->user_pixel_stride = 4;
            ch->user_line_stride = 4 * w;
            ch->user_data_type = EXR_PIXEL_FLOAT;
            ch->user_bytes_per_element = 4;
            ch->decode_to_ptr = (uint8_t *)(planes + (size_t)c * lines * w);
        }
        if (!started) {
            rv = exr_decoding_choose_default_routines(ctx, 0, &dec);
            started = 1;
            if (rv != EXR_ERR_SUCCESS) break;
        }
        rv = exr_decoding_run(ctx, 0, &dec);
        if (rv != EXR_ERR_SUCCESS) break;
        have_z |= present[4];
        for (l = 0; l < ci.height && y + l < h; l++) {
            float *dst = out + (size_t)(h - 1 - (y + l)) * w * 4;
            float *zd = zout + (size_t)(h - 1 - (y + l)) * w;
            for (x = 0; x < w; x++) {
                size_t o = (size_t)l * w + x, plane = (size_t)lines * w;
                int c;
                for (c = 0; c < 4; c++)
                    if (present[c]) dst[x * 4 + rgba_slot[c]] = planes[c * plane + o];
                if (present[4]) zd[x] = planes[4 * plane + o];
            }
        }
    }
    if (started) exr_decoding_destroy(ctx, &dec);
    free(planes);
    if (rv != EXR_ERR_SUCCESS) {
        free(out); free(zout);
        return fail(&ctx, path, "cannot read pixels", rv);
    }
    exr_finish(&ctx);
    *width = w;
    *height = h;
    *rgba = out;
    if (depth && have_z) *depth = zout;
    else free(zout);
    return 0;
}

static int active_count(const scene_layered *img, size_t p)
{
    int n = 0;
    while (n < img->num_layers
           && img->color[(p * (size_t)img->num_layers + (size_t)n) * 4 + 3] != 0.0f)
        n++;
    return n;
}

static int write_deep(const char *path, const scene_layered *img, int with_back)
{
    exr_context_t ctx = NULL;
    exr_result_t rv = EXR_ERR_SUCCESS;
    int part, lines, y, w, h, L;
    const int nchan = with_back ? 6 : 5;
    int32_t *table = NULL;
    float *packed = NULL;
    if (!path || !img || img->width < 1 || img->height < 1 || img->num_layers < 0
        || img->width > 65536 || img->height > 65536
        || (img->num_layers > 0 && (!img->color || !img->depth || (with_back && !img->back))))
        return -1;
    if (!little_endian()) {
        fprintf(stderr, "exr_io: deep files need a little-endian host\n");
        return -1;
    }
    w = img->width; h = img->height; L = img->num_layers;
    if (start_part(&ctx, path, EXR_STORAGE_DEEP_SCANLINE, w, h,
                   EXR_COMPRESSION_NONE, nchan, &part))
        return -1;
    rv = exr_get_scanlines_per_chunk(ctx, part, &lines);
    if (rv != EXR_ERR_SUCCESS || lines != 1) return fail(&ctx, path, "chunk size", rv);
    table = (int32_t *)malloc(sizeof(int32_t) * (size_t)w);
    packed = (float *)malloc(sizeof(float) * ((size_t)w * (size_t)(L > 0 ? L : 1) * nchan));
    if (!table || !packed) {
        free(table); free(packed);
        return fail(&ctx, path, "out of memory", EXR_ERR_OUT_OF_MEMORY);
    }
    for (y = 0; y < h && rv == EXR_ERR_SUCCESS; y++) {
        int row = h - 1 - y, x, c;
        int32_t total = 0;
        size_t at = 0;
        for (x = 0; x < w; x++) {
            total += active_count(img, (size_t)row * w + x);
            table[x] = total;
        }
        for (c = 0; c < nchan; c++)
            for (x = 0; x < w; x++) {
                size_t p = (size_t)row * w + x, base = p * (size_t)L;
                int n = active_count(img, p), s;
                for (s = 0; s < n; s++)
                    packed[at++] = c < 4 ? img->color[(base + s) * 4 + rgba_slot[c]]
                                 : c == 4 ? img->depth[base + s] : img->back[base + s];
            }
        rv = exr_write_deep_scanline_chunk(ctx, part, y, packed,
                                           (uint64_t)total * 4 * (uint64_t)nchan,
                                           (uint64_t)total * 4 * (uint64_t)nchan,
                                           table, (uint64_t)w * 4);
    }
    free(table);
    free(packed);
    if (rv != EXR_ERR_SUCCESS) return fail(&ctx, path, "cannot write samples", rv);
    rv = exr_finish(&ctx);
    return rv == EXR_ERR_SUCCESS ? 0 : -1;
}

int scene_exr_write_deep(const char *path, const scene_layered *img)
{
    return write_deep(path, img, 0);
}

int scene_exr_write_deep_volume(const char *path, const scene_layered *img)
{
    return write_deep(path, img, 1);
}

int scene_exr_read_deep(const char *path, scene_layered *out)
{
    exr_context_t ctx = NULL;
    exr_attr_box2i_t dw;
    exr_compression_t comp;
    const exr_attr_chlist_t *chans = NULL;
    exr_result_t rv;
    int w, h, y, x, c, pass, maxn = 0, order[6], nchan = 0, seen = 0;
    int32_t *table = NULL;
    float *packed = NULL;
    size_t packed_cap = 0;

    if (!out) return -1;
    memset(out, 0, sizeof(*out));
    if (!path || !little_endian()) return -1;
    if (open_read(&ctx, path, EXR_STORAGE_DEEP_SCANLINE, &w, &h)) return -1;
    exr_get_data_window(ctx, 0, &dw);
    rv = exr_get_compression(ctx, 0, &comp);
    if (rv == EXR_ERR_SUCCESS && comp != EXR_COMPRESSION_NONE) rv = EXR_ERR_FEATURE_NOT_IMPLEMENTED;
    if (rv == EXR_ERR_SUCCESS) rv = exr_get_channels(ctx, 0, &chans);
    if (rv == EXR_ERR_SUCCESS) {
        nchan = chans->num_channels;
        if (nchan != 5 && nchan != 6) rv = EXR_ERR_INVALID_ATTR;
    }
    /* A B G R Z, and ZBack in a file of volumes: each once, all FLOAT. */
    for (c = 0; rv == EXR_ERR_SUCCESS && c < nchan; c++) {
        order[c] = chan_index(chans->entries[c].name.str);
        if (order[c] < 0 || (seen & (1 << order[c]))
            || chans->entries[c].pixel_type != EXR_PIXEL_FLOAT)
            rv = EXR_ERR_INVALID_ATTR;
        else
            seen |= 1 << order[c];
    }
    if (rv == EXR_ERR_SUCCESS && (seen & 31) != 31) rv = EXR_ERR_INVALID_ATTR;
    if (rv != EXR_ERR_SUCCESS)
        return fail(&ctx, path, "not an uncompressed float A B G R Z [ZBack] deep file", rv);
    table = (int32_t *)malloc(sizeof(int32_t) * (size_t)w);
    if (!table) return fail(&ctx, path, "out of memory", EXR_ERR_OUT_OF_MEMORY);

    /* Pass 0 finds the largest sample count, pass 1 fills the image. */
    for (pass = 0; pass < 2 && rv == EXR_ERR_SUCCESS; pass++) {
        if (pass == 1) {
            /* Colour 0, depths 1; back in depth's block for a ZBack file. */
            if (scene_layered_alloc(out, w, h, maxn, nchan == 6)) {
                rv = EXR_ERR_OUT_OF_MEMORY;
                break;
            }
        }
        for (y = 0; y < h && rv == EXR_ERR_SUCCESS; y++) {
            exr_chunk_info_t ci;
            int32_t prev = 0, total;
            rv = exr_read_scanline_chunk_info(ctx, 0, dw.min.y + y, &ci);
            if (rv != EXR_ERR_SUCCESS) break;
            if (ci.sample_count_table_size != (uint64_t)w * 4 || ci.height != 1) {
                rv = EXR_ERR_CORRUPT_CHUNK;
                break;
            }
            if (pass == 1 && ci.packed_size > packed_cap * sizeof(float)) {
                free(packed);
                packed_cap = (size_t)(ci.packed_size / sizeof(float)) + 1;
                packed = (float *)malloc(packed_cap * sizeof(float));
                if (!packed) { rv = EXR_ERR_OUT_OF_MEMORY; break; }
            }
            rv = exr_read_deep_chunk(ctx, 0, &ci, pass == 1 ? (void *)packed : NULL, table);
            if (rv != EXR_ERR_SUCCESS) break;
            total = table[w - 1];
            if (total < 0 || (uint64_t)total * 4 * (uint64_t)nchan != ci.packed_size) {
                rv = EXR_ERR_CORRUPT_CHUNK;
                break;
            }
            for (x = 0; x < w; x++) {
                int n = table[x] - prev;
                if (n < 0) { rv = EXR_ERR_CORRUPT_CHUNK; break; }
                if (n > maxn) {
                    if (pass == 1) { rv = EXR_ERR_CORRUPT_CHUNK; break; }
                    maxn = n;
                }
                if (pass == 1) {
                    size_t base = ((size_t)(h - 1 - y) * w + x) * (size_t)maxn;
                    int s;
                    for (c = 0; c < nchan; c++)
                        for (s = 0; s < n; s++) {
                            float v = packed[(size_t)c * total + prev + s];
                            if (order[c] == 4) out->depth[base + s] = v;
                            else if (order[c] == 5) out->back[base + s] = v;
                            else out->color[(base + s) * 4 + rgba_slot[order[c]]] = v;
                        }
                }
                prev = table[x];
            }
        }
    }
    free(table);
    free(packed);
    if (rv != EXR_ERR_SUCCESS) {
        scene_layered_free(out);
        return fail(&ctx, path, "cannot read samples", rv);
    }
    exr_finish(&ctx);
    return 0;
}
