// volfocus-kiosk: the fullscreen viewer. Thin: SDL2 window and GLES 3
// context, the main loop, and the glue between input/, kiosk/ui (the state
// machine and the Scene), src/render (the panes) and the overlays.
//
// Its options: volfocus-kiosk --help (kKioskUsage, kiosk/app/KioskOptions.cpp).

#include "core/CommandLine.h"
#include "kiosk/app/Kiosk.h"

#include <SDL_ttf.h>

#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace {
void onSignal(int) { volfocus::kiosk::stopRequested() = true; }
}  // namespace

int main(int argc, char** argv) {
    using namespace volfocus::kiosk;
    auto options = parseOptions(argc, argv);
    if (!options) return volfocus::usageError("volfocus-kiosk", options.error().message, kKioskUsage);
    if (options->help) {
        std::fputs(kKioskUsage, stdout);
        return 0;
    }
    if (options->kioskMode && geteuid() == 0 && !options->allowRoot) {
        std::fprintf(stderr, "volfocus-kiosk: refusing to run as root in kiosk mode; run it as the volfocus user "
                             "(systemd/volfocus-kiosk.service) or pass --allow-root on a desk.\n");
        return 2;
    }
    std::signal(SIGTERM, onSignal);
    std::signal(SIGINT, onSignal);
    // A kiosk takes the joystick whether or not its window has the focus
    // (on KMS there is no window manager to give it).
    SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
    if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_JOYSTICK | SDL_INIT_GAMECONTROLLER) != 0) {
        std::fprintf(stderr, "volfocus-kiosk: SDL does not start: %s.\n", SDL_GetError());
        return 1;
    }
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_ES);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
    SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 0);
    SDL_GL_SetAttribute(SDL_GL_DOUBLEBUFFER, 1);
    Uint32 flags = SDL_WINDOW_OPENGL | SDL_WINDOW_ALLOW_HIGHDPI;
    if (options->fullscreen) flags |= SDL_WINDOW_FULLSCREEN_DESKTOP;
    SDL_Window* window = SDL_CreateWindow("VolFocus", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, options->width,
                                          options->height, flags);
    if (!window) {
        std::fprintf(stderr, "volfocus-kiosk: no window (video driver %s): %s.\n", SDL_GetCurrentVideoDriver(),
                     SDL_GetError());
        SDL_Quit();
        return 1;
    }
    SDL_GLContext context = SDL_GL_CreateContext(window);
    if (!context) {
        std::fprintf(stderr, "volfocus-kiosk: no OpenGL ES 3.0 context (video driver %s): %s.\n",
                     SDL_GetCurrentVideoDriver(), SDL_GetError());
        SDL_DestroyWindow(window);
        SDL_Quit();
        return 1;
    }
    SDL_GL_SetSwapInterval(options->framesOut.empty() ? 1 : 0);
    SDL_ShowCursor(options->fullscreen ? SDL_DISABLE : SDL_ENABLE);
    int rc = 0;
    {
        Kiosk kiosk(*options, window);
        rc = kiosk.run();
    }
    TTF_Quit();
    SDL_GL_DeleteContext(context);
    SDL_DestroyWindow(window);
    SDL_Quit();
    return rc;
}
