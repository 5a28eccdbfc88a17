/* report.c - the main job's pictures, its table on stdout and
 * report.json. */
#include "mainjob.h"

#include "compare.h"
#include "exr_io.h"
#include "png_io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PATH_SIZE 4200

/* Background of the PNGs (the EXRs keep alpha). */
static const float png_bg[3] = {0.08f, 0.08f, 0.10f};
/* Error at which the heat map turns white. */
#define HEAT_SCALE 0.1

static int write_pair(const mj_options *o, const char *stem, int frame, const float *rgba)
{
    char path[PATH_SIZE];
    int rc;
    mj_path(path, sizeof(path), o->out_dir, stem, frame, o->frames, "exr");
    rc = scene_exr_write_rgba(path, o->width, o->height, rgba, NULL);
    mj_path(path, sizeof(path), o->out_dir, stem, frame, o->frames, "png");
    return rc | scene_png_write(path, o->width, o->height, rgba, png_bg);
}

int mj_write_frame_images(const mj_options *o, int frame, const float *truth,
                          const float *layered, const float *classic)
{
    const size_t pixels = (size_t)o->width * (size_t)o->height;
    char path[PATH_SIZE];
    const float *row[4];
    float *heat = (float *)malloc(sizeof(float) * 4 * pixels);
    int rc;
    if (!heat) return -1;
    rc = write_pair(o, "ground_truth", frame, truth) | write_pair(o, "layered", frame, layered)
       | write_pair(o, "classic", frame, classic);
    scene_error_heatmap(classic, truth, pixels, HEAT_SCALE, heat);
    row[0] = truth;
    row[1] = layered;
    row[2] = classic;
    row[3] = heat;
    mj_path(path, sizeof(path), o->out_dir, "side_by_side", frame, o->frames, "png");
    rc |= scene_png_write_row(path, o->width, o->height, 4, row, png_bg, 8);
    free(heat);
    return rc;
}

/* Float: each fragment's colour and alpha are rounded once from the ray
 * caster's double sums (2^-24 on the result: colour plus alpha times what
 * lies behind), then one float blend step rounds three times (2^-25 each,
 * values <= 1); errors behind are only attenuated.  The ground truth
 * rounds once and may stop a ray 2^-24 early.  Per fragment 5*2^-25 plus
 * 3*2^-25 in all is below (n + 1)*2^-22.  Bytes: each fragment's colour
 * and alpha are rounded to 1/510 (1/255 on the result) and the blended
 * pixel once more. */
double mj_layered_bound(int fragments, int float_colour)
{
    double b = (fragments + 1) * ldexp(1.0, -22);
    if (!float_colour) b += (fragments + 0.5) / 255.0;
    return b;
}

typedef struct summary {
    double render, generate, preblend, truth;
    double lay[MJ_NUM_TIMES], cls[MJ_NUM_TIMES], lay_bytes, cls_bytes;
    double err_lay[2], err_cls[2], bound;
} summary;

/* Times and bytes: mean over frames; errors: worst frame; bound: the
 * tightest frame's. */
static void summarise(const mj_run *run, summary *s)
{
    const int n = run->opt->frames;
    int f, i;
    memset(s, 0, sizeof(*s));
    for (f = 0; f < n; f++) {
        const mj_frame *fr = &run->frames[f];
        s->render += fr->render / n;
        s->generate += fr->generate / n;
        s->preblend += fr->preblend / n;
        s->truth += fr->truth / n;
        for (i = 0; i < MJ_NUM_TIMES; i++) {
            s->lay[i] += fr->layered.seconds[i] / n;
            s->cls[i] += fr->classic.seconds[i] / n;
        }
        s->lay_bytes += fr->layered.bytes_sent / n;
        s->cls_bytes += fr->classic.bytes_sent / n;
        for (i = 0; i < 2; i++) {
            if (fr->err_layered[i] > s->err_lay[i]) s->err_lay[i] = fr->err_layered[i];
            if (fr->err_classic[i] > s->err_cls[i]) s->err_cls[i] = fr->err_classic[i];
        }
        if (f == 0 || fr->bound < s->bound) s->bound = fr->bound;
    }
}

static const char *const time_names[MJ_NUM_TIMES] = {
    "compress", "composite", "  merge", "  blend", "collect", "total draw"};
static const char *const json_names[MJ_NUM_TIMES] = {
    "compress", "composite", "merge", "blend", "collect", "total_draw"};

void mj_print_report(const mj_run *run)
{
    const mj_options *o = run->opt;
    summary s;
    int r, i;
    summarise(run, &s);
    printf("mainjob: %d ranks, image %dx%d %s, volume %dx%dx%d (seed %llu), blocks %dx%dx%d %s"
           " (%d face contacts), strategy %s, single-image %s, %d frame%s\n",
           run->num_ranks, o->width, o->height, o->float_colour ? "RGBA_FLOAT" : "RGBA_UBYTE",
           o->vol[0], o->vol[1], o->vol[2], o->seed, o->blocks[0], o->blocks[1],
           o->blocks[2], scene_assign_name(o->assign), run->face_contacts,
           mj_strategy_name(o->strategy), mj_single_image_name(o->single_image),
           o->frames, o->frames == 1 ? "" : "s");
    printf("layers per rank:");
    for (r = 0; r < run->num_ranks; r++) printf(" %d", run->layers[r]);
    printf(" (sum %d); classic order, front first:", run->total_layers);
    for (r = 0; r < run->num_ranks; r++) printf(" %d", run->order[r]);
    printf("%s\n", run->unordered ? " (ignored: the strategy does not order)" : "");
    printf("%-28s %12s %12s\n", o->frames > 1 ? "ms, slowest rank, mean" : "ms, slowest rank",
           "layered", "classic");
    printf("%-28s %12.1f %12s\n", o->load_dir ? "render (loaded)" : "render", 1e3 * s.render,
           "same");
    printf("%-28s %12s %12.1f\n", "pre-blend", "-", 1e3 * s.preblend);
    for (i = 0; i < MJ_NUM_TIMES; i++) {
        if (i == MJ_T_MERGE)
            printf("%-28s %12.2f %12s\n", time_names[i], 1e3 * s.lay[i], "-");
        else
            printf("%-28s %12.2f %12.2f\n", time_names[i], 1e3 * s.lay[i], 1e3 * s.cls[i]);
    }
    printf("%-28s %12.0f %12.0f\n", "bytes sent, all ranks", s.lay_bytes, s.cls_bytes);
    printf("%-28s %12.3g %12.3g\n", "RMSE vs ground truth", s.err_lay[0], s.err_cls[0]);
    printf("%-28s %12.3g %12.3g\n", "max error vs ground truth", s.err_lay[1], s.err_cls[1]);
    printf("%-28s %12.3g %12s\n", "allowed max error", s.bound, "-");
    if (o->load_dir)
        printf("other: ground truth loaded in %.1f ms\n", 1e3 * s.truth);
    else
        printf("other: generate blocks %.1f ms; ground truth: generate %.1f ms, render %.1f ms\n",
               1e3 * s.generate, 1e3 * run->truth_generate, 1e3 * s.truth);
}

static void json_times(FILE *f, const char *name, const mj_composite *c, const char *end)
{
    int i;
    fprintf(f, "\"%s\": {", name);
    for (i = 0; i < MJ_NUM_TIMES; i++) fprintf(f, "\"%s\": %.6g, ", json_names[i], c->seconds[i]);
    fprintf(f, "\"bytes_sent\": %.0f, \"icet_error\": %s}%s", c->bytes_sent,
            c->icet_error ? "true" : "false", end);
}

int mj_write_json(const mj_run *run)
{
    const mj_options *o = run->opt;
    char path[PATH_SIZE];
    FILE *f;
    summary s;
    mj_composite lay, cls;
    int r, k;
    summarise(run, &s);
    memset(&lay, 0, sizeof(lay));
    memset(&cls, 0, sizeof(cls));
    memcpy(lay.seconds, s.lay, sizeof(s.lay));
    memcpy(cls.seconds, s.cls, sizeof(s.cls));
    lay.bytes_sent = s.lay_bytes;
    cls.bytes_sent = s.cls_bytes;
    for (k = 0; k < o->frames; k++) {
        lay.icet_error |= run->frames[k].layered.icet_error;
        cls.icet_error |= run->frames[k].classic.icet_error;
    }
    mj_path(path, sizeof(path), o->out_dir, "report", -1, 1, "json");
    f = fopen(path, "w");
    if (!f) {
        perror(path);
        return -1;
    }
    fprintf(f, "{\n  \"ranks\": %d,\n  \"image\": [%d, %d],\n  \"colour_format\": \"%s\",\n",
            run->num_ranks, o->width, o->height, o->float_colour ? "float" : "ubyte");
    fprintf(f, "  \"volume\": [%d, %d, %d],\n  \"seed\": %llu,\n  \"blocks\": [%d, %d, %d],\n",
            o->vol[0], o->vol[1], o->vol[2], o->seed, o->blocks[0], o->blocks[1], o->blocks[2]);
    fprintf(f, "  \"assign\": \"%s\",\n  \"face_contacts\": %d,\n  \"strategy\": \"%s\",\n"
            "  \"single_image_strategy\": \"%s\",\n  \"classic_order_ignored\": %s,\n"
            "  \"loaded_render\": %s,\n",
            scene_assign_name(o->assign), run->face_contacts, mj_strategy_name(o->strategy),
            mj_single_image_name(o->single_image), run->unordered ? "true" : "false",
            o->load_dir ? "true" : "false");
    fprintf(f, "  \"layers_per_rank\": [");
    for (r = 0; r < run->num_ranks; r++)
        fprintf(f, "%d%s", run->layers[r], r + 1 < run->num_ranks ? ", " : "");
    fprintf(f, "],\n  \"times_are\": \"seconds, slowest rank; bytes summed over ranks\",\n");
    fprintf(f, "  \"frames\": [\n");
    for (k = 0; k < o->frames; k++) {
        const mj_frame *fr = &run->frames[k];
        fprintf(f, "    {\"azimuth\": %.6g, \"render\": %.6g, \"generate\": %.6g, "
                "\"preblend\": %.6g, \"ground_truth\": %.6g,\n     ",
                fr->azimuth, fr->render, fr->generate, fr->preblend, fr->truth);
        json_times(f, "layered", &fr->layered, ",\n     ");
        json_times(f, "classic", &fr->classic, ",\n     ");
        fprintf(f, "\"error\": {\"layered\": {\"rmse\": %.6g, \"max\": %.6g, \"bound\": %.6g}, "
                "\"classic\": {\"rmse\": %.6g, \"max\": %.6g}}}%s\n",
                fr->err_layered[0], fr->err_layered[1], fr->bound, fr->err_classic[0],
                fr->err_classic[1], k + 1 < o->frames ? "," : "");
    }
    fprintf(f, "  ],\n  \"summary\": {\"frames\": %d, \"render\": %.6g, \"preblend\": %.6g, "
            "\"ground_truth\": %.6g, \"ground_truth_generate\": %.6g,\n    ",
            o->frames, s.render, s.preblend, s.truth, run->truth_generate);
    json_times(f, "layered", &lay, ",\n    ");
    json_times(f, "classic", &cls, ",\n    ");
    fprintf(f, "\"error\": {\"layered\": {\"rmse\": %.6g, \"max\": %.6g, \"bound\": %.6g}, "
            "\"classic\": {\"rmse\": %.6g, \"max\": %.6g}}},\n",
            s.err_lay[0], s.err_lay[1], s.bound, s.err_cls[0], s.err_cls[1]);
    fprintf(f, "  \"failures\": %d\n}\n", run->failures);
    if (fclose(f) != 0) return -1;
    return 0;
}
