// volfocus-kiosk: the fullscreen viewer. Thin: SDL2 window and GLES 3
// context, the main loop, and the glue between input/, kiosk/ui (the state
// machine and the Scene), src/render (the panes) and the overlays.
//
// Usage: volfocus-kiosk [options]
//   --windowed WxH         a window of that size instead of fullscreen
//   --cases DIR            the case library (default $VOLFOCUS_CASES, else /var/lib/volfocus/cases)
//   --case ID              open this case at start (a library case, or phantom-tiny, -small, -full)
//   --state-dir DIR        persist the view (resume after a crash) and snapshots here
//   --record FILE          record the session of the opened case
//   --play FILE            play a recorded session
//   --frames-out DIR       write every frame as PNG (headless; fixed 30 Hz clock)
//   --frames N             stop after N frames
//   --joystick-script FILE drive a virtual SDL joystick (tests)
//   --evdev-replay FILE    replay a recorded 3D-mouse stream (tests, demos)
//   --no-evdev             do not look for 3D mice in /dev/input
//   --kiosk                production mode: refuses to run as root
//   --allow-root           ... unless this is given (desks, tests)
//   --status FILE          write the machine state and scene after every frame (tests)
//   --timing               print frame times and input-to-swap latency (median, p95, max) at exit
//   --resource-report N    every N frames (and at exit) log the live GL objects per kind, open file
//                          descriptors and resident memory: leaks show in the journal (soak test)
//   --debug-hang-after S   TEST ONLY: the render loop hangs for good S seconds after the start, so that
//                          a test sees the systemd watchdog pings stop (never in the service unit)

#include "kiosk/Kiosk.h"

#include <SDL_ttf.h>

#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace {
void onSignal(int) { volfocus::kiosk::stopRequested() = true; }
} // namespace

int main(int argc, char** argv) {
    using namespace volfocus::kiosk;
    auto options = parseOptions(argc, argv);
    if (!options) return 2;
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
