/* ranks: 1 */
/* t_scene_store.c - stored renders (apps/scene/store.h): a rendered
 * layered image comes back bit for bit with its key, an empty one keeps its
 * size, and a wrong key, a cut file, trailing bytes or a foreign file are
 * refused with the documented codes. */
#include "harness.h"

#include "scene_fixture.h"
#include "scene/store.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void temp_path(char *buf, size_t n, const char *what)
{
    snprintf(buf, n, "/tmp/t_scene_store_%ld_%s.bin", (long)getpid(), what);
}

static long file_size(const char *path)
{
    FILE *f = fopen(path, "rb");
    long n = -1;
    if (f && fseek(f, 0, SEEK_END) == 0) n = ftell(f);
    if (f) fclose(f);
    return n;
}

/* Copies the first `keep` bytes of src to dst and appends `extra` (may be 0). */
static long copy_prefix(const char *src, const char *dst, long keep, const char *extra)
{
    FILE *in = fopen(src, "rb"), *out = fopen(dst, "wb");
    long n = 0;
    int c;
    if (!in || !out) {
        if (in) fclose(in);
        if (out) fclose(out);
        return -1;
    }
    while ((keep < 0 || n < keep) && (c = fgetc(in)) != EOF) {
        fputc(c, out);
        n++;
    }
    if (extra) fputs(extra, out);
    fclose(in);
    fclose(out);
    return n;
}

static void render_round_trip(void)
{
    char path[256], cut[256];
    const char *key = "t_scene_store: rank 1 of 3, 31^3, 64x40";
    scene_layered img, back;
    size_t slots;
    long size;

    th_config("scene store: rendered layered image round trip and refusals");
    scene_fixture_render(&img);
    slots = (size_t)img.width * img.height * (size_t)img.num_layers;
    temp_path(path, sizeof(path), "render");
    TH_CHECK(scene_store_write(path, key, &img) == 0, "write");
    TH_CHECK(scene_store_read(path, key, &back) == 0, "read");
    TH_CHECK(back.width == img.width && back.height == img.height
             && back.num_layers == img.num_layers, "size %dx%dx%d", back.width, back.height,
             back.num_layers);
    if (back.num_layers == img.num_layers && back.color && back.depth) {
        TH_CHECK_BYTES(back.color, img.color, slots * 4 * sizeof(float));
        TH_CHECK_BYTES(back.depth, img.depth, slots * sizeof(float));
    }
    scene_layered_free(&back);
    TH_CHECK(scene_store_read(path, NULL, &back) == 0 && back.num_layers == img.num_layers,
             "a NULL key accepts any file");
    scene_layered_free(&back);

    fprintf(stderr, "(six expected scene_store errors follow)\n");
    TH_CHECK(scene_store_read(path, "another key", &back) == -2 && back.color == NULL,
             "a wrong key was accepted");
    /* 8 magic + 4 marker + 4 length + key + 12 sizes, then the data. */
    size = file_size(path);
    TH_CHECK_INT(size, 28 + (long)strlen(key) + (long)(slots * 5 * sizeof(float)));
    temp_path(cut, sizeof(cut), "cut");
    TH_CHECK(copy_prefix(path, cut, size - 1, NULL) == size - 1, "copy");
    TH_CHECK(scene_store_read(cut, key, &back) == -1 && back.color == NULL,
             "a file one byte short was accepted");
    TH_CHECK(copy_prefix(path, cut, -1, "x") == size, "copy");
    TH_CHECK(scene_store_read(cut, key, &back) == -1, "trailing bytes were accepted");
    TH_CHECK(copy_prefix(path, cut, 4, "XXXXXXXXXXXXXXXXXXXXXXXXXXXX") == 4, "copy");
    TH_CHECK(scene_store_read(cut, key, &back) == -1, "a foreign file was accepted");
    remove(cut);
    TH_CHECK(scene_store_read(cut, key, &back) == -1, "a missing file was read");
    remove(path);

    /* A rank with nothing to show keeps its size and no buffers. */
    scene_layered_free(&img);
    img.width = 5;
    img.height = 3;
    TH_CHECK(scene_store_write(path, key, &img) == 0, "write empty");
    TH_CHECK(scene_store_read(path, key, &back) == 0 && back.width == 5 && back.height == 3
             && back.num_layers == 0 && back.color == NULL, "empty image read back as %dx%dx%d",
             back.width, back.height, back.num_layers);
    remove(path);
    img.width = 0;
    TH_CHECK(scene_store_write(path, key, &img) == -1, "width 0 accepted");
    th_config_end();
}

int t_scene_store(void)
{
    render_round_trip();
    return 0;
}
