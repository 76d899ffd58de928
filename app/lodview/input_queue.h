// lodview window: input from GLFW's callbacks, queued and handed to Dear ImGui one transition
// per key or button per frame.
//
// ImGui 1.86's GLFW backend writes key state straight into io.KeysDown from the callbacks, and
// ImGui compares that state once per frame: a key pressed and released within one slow frame
// (1-4 s on llvmpipe with a large field) is never seen. Here the callbacks only append to a
// queue; at the start of each frame the queue is drained into the backend's own callbacks in
// order, stopping before an event that would flip a key or button already flipped in this
// frame. Every press reaches ImGui, at the price of one frame per transition of the same key.
// Three refinements keep that price off what needs no frame of its own, and keep what a press
// means: while a text field has the keyboard, printable keys pass freely (their text comes as
// characters, which always pass); a modifier that changes after a key press waits for the next
// frame (Shift released with '=' would turn '+' into '='); and a cursor move after a button
// transition waits too (a click is seen where it happened).
#pragma once

#include <deque>
#include <string>

struct GLFWwindow;

namespace lodview {

class InputQueue {
public:
    enum class Kind { Key, Char, Button, Scroll, Move };
    struct Event {
        Kind kind;
        int code = 0;   ///< GLFW key, button, or the character
        int action = 0; ///< GLFW_PRESS / GLFW_RELEASE / GLFW_REPEAT
        int mods = 0;
        double dx = 0, dy = 0; ///< scroll; Move: the cursor's new window position
    };

    /// Takes over GLFW's key, char, mouse-button and scroll callbacks of `window` (ImGui's backend
    /// must be initialised with install_callbacks = false; this forwards to it). The window's
    /// user pointer becomes this queue (the application's own data: `user`).
    void install(GLFWwindow* window);
    /// What the application hangs on the window (lodview: its Viewer), for its other callbacks.
    void* user = nullptr;
    void push(const Event& e) { queue_.push_back(e); }
    /// Hands the events of this frame to ImGui's backend. Call before ImGui_ImplGlfw_NewFrame;
    /// `typing`: a text field has the keyboard (ImGui's WantTextInput of the last frame).
    void drain(bool typing = false);
    bool empty() const { return queue_.empty(); }
    /// Call between ImGui_ImplGlfw_NewFrame and ImGui::NewFrame: a button whose press has been
    /// handed over and whose release has not is held down for ImGui. The 1.86 backend reads a
    /// press from its callback for one frame only and otherwise asks the window system, which
    /// knows nothing of a scripted press; without this a scripted drag would be a click.
    void hold_buttons() const;

    /// Reads a scripted event file: one event a line, `FRAME key NAME press|release|tap`
    /// (`tap`: press and release in the same frame), `FRAME char C`, `FRAME text STRING` (one
    /// char event per character), `FRAME button left|right|middle press|release`, `FRAME scroll
    /// DY`, `FRAME move X Y` (the cursor, in window pixels); `#` starts a comment. NAME: a letter
    /// or digit, minus, equal, slash, kp_add, kp_subtract, page_up, page_down, home, end, f1,
    /// escape, enter, backspace, optionally after `shift+` or `ctrl+`. The events enter the queue at their frame, as if
    /// the callbacks had delivered them then. Throws std::runtime_error naming the file and line.
    void load_script(const std::string& path);
    /// Moves the scripted events of `frame` into the queue.
    void feed_script(long long frame);
    bool script_done() const { return script_.empty(); }

private:
    GLFWwindow* window_ = nullptr;
    std::deque<Event> queue_;
    bool held_[8] = {}; ///< buttons pressed and not yet released, as handed to ImGui
    std::deque<std::pair<long long, Event>> script_;
};

} // namespace lodview
