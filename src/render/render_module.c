/* The entry table of levitator-render.so (render_module.h). Linked into the
 * module only: its version script exports levr_module and nothing else, so
 * the module's own copies of the core code it uses stay private to it. */
#include "render/render_module.h"
#include "levitator/version.h"

const LevrModule *levr_module(void)
{
    static const LevrModule m = {
        .abi = LEVR_MODULE_ABI,
        .version = LEV_VERSION,
        .layout = LEVR_MODULE_LAYOUT,
        .create_gl = levr_create_gl,
        .gl_backend = levr_gl_backend,
        .draw = levr_draw,
        .pixels = levr_pixels,
        .last_error = levr_last_error,
        .destroy = levr_destroy,
        .project = levr_project,
        .video_create = levr_video_create,
        .video_observe = levr_video_observe,
        .video_finish = levr_video_finish,
        .video_abort = levr_video_abort,
        .recorder_create = levr_recorder_create,
        .recorder_observe = levr_recorder_observe,
        .recorder_finish = levr_recorder_finish,
        .recorder_destroy = levr_recorder_destroy,
        .plot_panels = leva_plot_panels,
        .plot_bode = leva_plot_bode,
        .plot_rlocus = leva_plot_rlocus,
        .recorder_prepare = levr_recorder_prepare,
        .recorder_commit = levr_recorder_commit,
    };
    return &m;
}
