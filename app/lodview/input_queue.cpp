// lodview window: queued input (see input_queue.h).
#include "lodview/input_queue.h"

#include <GLFW/glfw3.h>
#include <imgui_impl_glfw.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace lodview {

namespace {

// The window's user pointer is its InputQueue (install()).
InputQueue* queue_of(GLFWwindow* window) { return static_cast<InputQueue*>(glfwGetWindowUserPointer(window)); }

void on_key(GLFWwindow* window, int key, int, int action, int mods) {
    if (InputQueue* q = queue_of(window)) q->push({InputQueue::Kind::Key, key, action, mods});
}
void on_char(GLFWwindow* window, unsigned int c) {
    if (InputQueue* q = queue_of(window)) q->push({InputQueue::Kind::Char, int(c)});
}
void on_button(GLFWwindow* window, int button, int action, int mods) {
    if (InputQueue* q = queue_of(window)) q->push({InputQueue::Kind::Button, button, action, mods});
}
void on_scroll(GLFWwindow* window, double dx, double dy) {
    if (InputQueue* q = queue_of(window)) q->push({InputQueue::Kind::Scroll, 0, 0, 0, dx, dy});
}

int key_code(const std::string& name) {
    static const std::map<std::string, int> named = {{"minus", GLFW_KEY_MINUS},
                                                     {"equal", GLFW_KEY_EQUAL},
                                                     {"slash", GLFW_KEY_SLASH},
                                                     {"kp_add", GLFW_KEY_KP_ADD},
                                                     {"kp_subtract", GLFW_KEY_KP_SUBTRACT},
                                                     {"page_up", GLFW_KEY_PAGE_UP},
                                                     {"page_down", GLFW_KEY_PAGE_DOWN},
                                                     {"home", GLFW_KEY_HOME},
                                                     {"end", GLFW_KEY_END},
                                                     {"f1", GLFW_KEY_F1},
                                                     {"escape", GLFW_KEY_ESCAPE},
                                                     {"enter", GLFW_KEY_ENTER},
                                                     {"shift", GLFW_KEY_LEFT_SHIFT},
                                                     {"backspace", GLFW_KEY_BACKSPACE}};
    auto it = named.find(name);
    if (it != named.end()) return it->second;
    if (name.size() == 1 && std::isalpha((unsigned char)name[0])) return GLFW_KEY_A + (std::toupper(name[0]) - 'A');
    if (name.size() == 1 && std::isdigit((unsigned char)name[0])) return GLFW_KEY_0 + (name[0] - '0');
    return -1;
}

} // namespace

void InputQueue::install(GLFWwindow* window) {
    window_ = window;
    glfwSetWindowUserPointer(window, this);
    glfwSetKeyCallback(window, on_key);
    glfwSetCharCallback(window, on_char);
    glfwSetMouseButtonCallback(window, on_button);
    glfwSetScrollCallback(window, on_scroll);
    // focus and cursor-enter go straight to the backend: they are states, not presses
    glfwSetWindowFocusCallback(window, ImGui_ImplGlfw_WindowFocusCallback);
    glfwSetCursorEnterCallback(window, ImGui_ImplGlfw_CursorEnterCallback);
}

namespace {

bool is_modifier(int key) {
    return key == GLFW_KEY_LEFT_SHIFT || key == GLFW_KEY_RIGHT_SHIFT || key == GLFW_KEY_LEFT_CONTROL ||
           key == GLFW_KEY_RIGHT_CONTROL || key == GLFW_KEY_LEFT_ALT || key == GLFW_KEY_RIGHT_ALT ||
           key == GLFW_KEY_LEFT_SUPER || key == GLFW_KEY_RIGHT_SUPER;
}

} // namespace

void InputQueue::drain(bool typing) {
    std::set<int> flipped_keys, flipped_buttons;
    bool key_pressed = false, button_flipped = false;
    while (!queue_.empty()) {
        const Event& e = queue_.front();
        if (e.kind == Kind::Key && e.action != GLFW_REPEAT) {
            // a printable key's text comes as a character; with Ctrl, Alt or Super it is a shortcut
            bool printable = e.code >= GLFW_KEY_SPACE && e.code <= GLFW_KEY_GRAVE_ACCENT &&
                             !(e.mods & (GLFW_MOD_CONTROL | GLFW_MOD_ALT | GLFW_MOD_SUPER));
            if (is_modifier(e.code)) {
                if (key_pressed) break; // what the press meant stays: the modifier changes next frame
                if (!flipped_keys.insert(e.code).second) break;
            } else if (!(typing && printable)) {
                if (!flipped_keys.insert(e.code).second) break; // its next transition: next frame
                key_pressed = key_pressed || e.action == GLFW_PRESS;
            }
        } else if (e.kind == Kind::Button) {
            if (!flipped_buttons.insert(e.code).second) break;
            button_flipped = true;
        } else if (e.kind == Kind::Move && button_flipped) {
            break; // the click lands where it was made
        }
        switch (e.kind) {
        case Kind::Key:
            ImGui_ImplGlfw_KeyCallback(window_, e.code, 0, e.action, e.mods);
            break;
        case Kind::Char:
            ImGui_ImplGlfw_CharCallback(window_, (unsigned int)e.code);
            break;
        case Kind::Button:
            ImGui_ImplGlfw_MouseButtonCallback(window_, e.code, e.action, e.mods);
            if (e.code >= 0 && e.code < 8) held_[e.code] = e.action == GLFW_PRESS;
            break;
        case Kind::Scroll:
            ImGui_ImplGlfw_ScrollCallback(window_, e.dx, e.dy);
            break;
        case Kind::Move: // the backend polls the cursor position each frame
            glfwSetCursorPos(window_, e.dx, e.dy);
            break;
        }
        queue_.pop_front();
    }
}

void InputQueue::hold_buttons() const {
    ImGuiIO& io = ImGui::GetIO();
    for (int b = 0; b < 5; ++b) // ImGuiIO::MouseDown's five
        io.MouseDown[b] = io.MouseDown[b] || held_[b];
}

void InputQueue::load_script(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the event script");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        if (size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::istringstream ss(line);
        long long frame;
        std::string kind;
        if (!(ss >> frame)) {
            if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
            throw std::runtime_error(path + ":" + std::to_string(number) + ": expected a frame number");
        }
        auto bad = [&](const std::string& what) {
            return std::runtime_error(path + ":" + std::to_string(number) + ": " + what);
        };
        if (!(ss >> kind) || frame < 0) throw bad("expected FRAME key|char|button|scroll ...");
        if (kind == "key") {
            std::string name, action;
            if (!(ss >> name >> action)) throw bad("expected key NAME press|release|tap");
            int mods = 0, modifier = 0;
            if (name.rfind("shift+", 0) == 0) {
                mods = GLFW_MOD_SHIFT, modifier = GLFW_KEY_LEFT_SHIFT;
                name = name.substr(6);
            } else if (name.rfind("ctrl+", 0) == 0) {
                mods = GLFW_MOD_CONTROL, modifier = GLFW_KEY_LEFT_CONTROL;
                name = name.substr(5);
            }
            int code = key_code(name);
            if (code < 0) throw bad("unknown key '" + name + "'");
            if (action != "press" && action != "release" && action != "tap")
                throw bad("unknown action '" + action + "'");
            if (mods) script_.push_back({frame, {Kind::Key, modifier, GLFW_PRESS, 0}});
            if (action != "release") script_.push_back({frame, {Kind::Key, code, GLFW_PRESS, mods}});
            if (action != "press") script_.push_back({frame, {Kind::Key, code, GLFW_RELEASE, mods}});
            if (mods) script_.push_back({frame, {Kind::Key, modifier, GLFW_RELEASE, 0}});
        } else if (kind == "char") {
            std::string c;
            if (!(ss >> c) || c.size() != 1) throw bad("expected char C");
            script_.push_back({frame, {Kind::Char, (unsigned char)c[0]}});
        } else if (kind == "text") {
            std::string text;
            if (!(ss >> text)) throw bad("expected text STRING");
            for (char c : text)
                script_.push_back({frame, {Kind::Char, (unsigned char)c}});
        } else if (kind == "move") {
            double x, y;
            if (!(ss >> x >> y)) throw bad("expected move X Y");
            script_.push_back({frame, {Kind::Move, 0, 0, 0, x, y}});
        } else if (kind == "button") {
            std::string which, action;
            if (!(ss >> which >> action)) throw bad("expected button left|right|middle press|release");
            int b = which == "left" ? 0 : which == "right" ? 1 : which == "middle" ? 2 : -1;
            if (b < 0 || (action != "press" && action != "release")) throw bad("bad button event");
            script_.push_back({frame, {Kind::Button, b, action == "press" ? GLFW_PRESS : GLFW_RELEASE, 0}});
        } else if (kind == "scroll") {
            double dy;
            if (!(ss >> dy)) throw bad("expected scroll DY");
            script_.push_back({frame, {Kind::Scroll, 0, 0, 0, 0.0, dy}});
        } else {
            throw bad("unknown event '" + kind + "'");
        }
    }
    std::stable_sort(script_.begin(), script_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

void InputQueue::feed_script(long long frame) {
    while (!script_.empty() && script_.front().first <= frame) {
        push(script_.front().second);
        script_.pop_front();
    }
}

} // namespace lodview
