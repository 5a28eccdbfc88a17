/* store.c - layered images on disk (see store.h for the layout). */
#include "store.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The last byte is the format: '1' front depths only, '2' with back. */
static const char magic[8] = {'S', 'C', 'N', 'L', 'A', 'Y', 'R', '1'};
static const uint32_t marker = 0x01020304u;

/* Limits a reader accepts, so a corrupt header cannot ask for huge memory. */
#define STORE_MAX_SIDE 65536
#define STORE_MAX_LAYERS 4096

static int put(FILE *f, const void *data, size_t size, size_t count)
{
    return count == 0 || fwrite(data, size, count, f) == count ? 0 : -1;
}

static int get(FILE *f, void *data, size_t size, size_t count)
{
    return count == 0 || fread(data, size, count, f) == count ? 0 : -1;
}

static int sizes_ok(int w, int h, int layers)
{
    return w >= 1 && h >= 1 && w <= STORE_MAX_SIDE && h <= STORE_MAX_SIDE
        && layers >= 0 && layers <= STORE_MAX_LAYERS
        && (size_t)w * (size_t)h <= ((size_t)-1) / 16 / sizeof(float) / (size_t)(layers + 1);
}

/* Element count of the colour buffer (sizes checked). */
static size_t color_floats(int w, int h, int layers)
{
    return (size_t)w * (size_t)h * (size_t)layers * 4;
}

static int write_file(const char *path, const char *key, const scene_layered *img,
                      int with_back)
{
    FILE *f;
    uint32_t n;
    int32_t dims[3];
    size_t nc;
    char head[8];
    int rc;
    if (!path || !key || !img) return -1;
    n = (uint32_t)strlen(key);
    if (n >= SCENE_STORE_KEY_MAX || !sizes_ok(img->width, img->height, img->num_layers)
        || (img->num_layers > 0 && (!img->color || !img->depth || (with_back && !img->back)))) {
        fprintf(stderr, "scene_store: %s: bad image or key\n", path);
        return -1;
    }
    f = fopen(path, "wb");
    if (!f) {
        perror(path);
        return -1;
    }
    nc = color_floats(img->width, img->height, img->num_layers);
    dims[0] = img->width;
    dims[1] = img->height;
    dims[2] = img->num_layers;
    memcpy(head, magic, sizeof(head));
    if (with_back) head[7] = '2';
    rc = put(f, head, 1, sizeof(head)) | put(f, &marker, sizeof(marker), 1)
       | put(f, &n, sizeof(n), 1) | put(f, key, 1, n) | put(f, dims, sizeof(dims[0]), 3)
       | put(f, img->color, sizeof(float), nc) | put(f, img->depth, sizeof(float), nc / 4);
    if (with_back) rc |= put(f, img->back, sizeof(float), nc / 4);
    if (fclose(f) != 0) rc = -1;
    if (rc) fprintf(stderr, "scene_store: cannot write %s\n", path);
    return rc;
}

int scene_store_write(const char *path, const char *key, const scene_layered *img)
{
    return write_file(path, key, img, 0);
}

int scene_store_write_back(const char *path, const char *key, const scene_layered *img)
{
    return write_file(path, key, img, 1);
}

int scene_store_read(const char *path, const char *key, scene_layered *out)
{
    FILE *f;
    char head[8], *stored = NULL;
    uint32_t mark = 0, n = 0;
    int32_t dims[3];
    size_t nc;
    int rc = -1, with_back = 0;
    if (!out) return -1;
    memset(out, 0, sizeof(*out));
    if (!path) return -1;
    f = fopen(path, "rb");
    if (!f) {
        perror(path);
        return -1;
    }
    if (get(f, head, 1, sizeof(head)) || memcmp(head, magic, sizeof(magic) - 1)
        || (head[7] != '1' && head[7] != '2')
        || get(f, &mark, sizeof(mark), 1) || mark != marker
        || get(f, &n, sizeof(n), 1) || n >= SCENE_STORE_KEY_MAX) {
        fprintf(stderr, "scene_store: %s is not a layered image file of this machine\n", path);
        goto done;
    }
    with_back = head[7] == '2';
    stored = (char *)malloc((size_t)n + 1);
    if (!stored || get(f, stored, 1, n)) goto short_file;
    stored[n] = '\0';
    if (key && strcmp(stored, key) != 0) {
        fprintf(stderr, "scene_store: %s holds\n  %s\nnot\n  %s\n", path, stored, key);
        rc = -2;
        goto done;
    }
    if (get(f, dims, sizeof(dims[0]), 3)) goto short_file;
    if (!sizes_ok(dims[0], dims[1], dims[2])) {
        fprintf(stderr, "scene_store: %s: bad size %dx%dx%d\n", path,
                (int)dims[0], (int)dims[1], (int)dims[2]);
        goto done;
    }
    nc = color_floats(dims[0], dims[1], dims[2]);
    if (scene_layered_alloc(out, dims[0], dims[1], dims[2], with_back)) {
        fprintf(stderr, "scene_store: %s: out of memory\n", path);
        goto done;
    }
    if (nc > 0) {
        if (get(f, out->color, sizeof(float), nc) || get(f, out->depth, sizeof(float), nc / 4)
            || (with_back && get(f, out->back, sizeof(float), nc / 4)))
            goto short_file;
    }
    if (fgetc(f) != EOF) {
        fprintf(stderr, "scene_store: %s: bytes after the image\n", path);
        goto done;
    }
    rc = 0;
    goto done;
short_file:
    fprintf(stderr, "scene_store: %s is cut short\n", path);
done:
    fclose(f);
    free(stored);
    if (rc) scene_layered_free(out);
    return rc;
}
