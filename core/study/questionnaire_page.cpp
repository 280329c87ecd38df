#include "core/study/questionnaire_page.h"

#include <nlohmann/json.hpp>

#include "core/common/markup_escape.h"
#include "core/common/atomic_file.h"

namespace gesturegen::study {

namespace {

// The page's script reads PAIRS (id + video path only) and does the rest in the browser.
constexpr const char* kPageHead = R"HTML(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>@TITLE@</title>
<style>
  body { font-family: system-ui, sans-serif; max-width: 70rem; margin: 1rem auto; padding: 0 1rem; color: #222; }
  video { width: 100%; background: #000; }
  .sides { display: flex; justify-content: space-around; font-weight: bold; font-size: 1.4rem; }
  fieldset { margin: 0.8rem 0; border: 1px solid #bbb; }
  legend { font-weight: 600; }
  label { margin-right: 1.5rem; }
  #progress { color: #555; }
  button { font-size: 1rem; padding: 0.4rem 1rem; margin-right: 0.5rem; }
  .hidden { display: none; }
</style>
</head>
<body>
<h1>@TITLE@</h1>
<section id="intro">
  <p>Each of the following videos shows the same speech twice, side by side: gestures <b>A</b> on the
  left, gestures <b>B</b> on the right. Watch each video (as often as you like), then answer. There are
  <span id="pair-count"></span> videos.</p>
  <p><label>Your name or rater id: <input id="rater" type="text" autocomplete="off"></label></p>
  <button id="start">Start</button>
</section>
<section id="question" class="hidden">
  <p id="progress"></p>
  <video id="video" controls playsinline preload="auto"></video>
  <div class="sides"><span>A</span><span>B</span></div>
  <fieldset id="q-diversity">
    <legend>Which side shows more diverse gestures? (required)</legend>
    <label><input type="radio" name="diversity" value="A"> A (left)</label>
    <label><input type="radio" name="diversity" value="B"> B (right)</label>
  </fieldset>
  <fieldset id="q-human_likeness">
    <legend>Which side looks more human-like? (optional)</legend>
    <label><input type="radio" name="human_likeness" value="A"> A</label>
    <label><input type="radio" name="human_likeness" value="B"> B</label>
    <label><input type="radio" name="human_likeness" value="same"> no preference</label>
  </fieldset>
  <fieldset id="q-smoothness">
    <legend>Which side moves more smoothly? (optional)</legend>
    <label><input type="radio" name="smoothness" value="A"> A</label>
    <label><input type="radio" name="smoothness" value="B"> B</label>
    <label><input type="radio" name="smoothness" value="same"> no preference</label>
  </fieldset>
  <button id="back">Back</button><button id="next" disabled>Next</button>
</section>
<section id="done" class="hidden">
  <p>Thank you. Please save your answers and send the file to the study organiser.</p>
  <a id="export" href="#" download="answers.json">Save answers (answers.json)</a>
</section>
<script>
const PAIRS = @PAIRS@;
)HTML";

constexpr const char* kPageScript = R"HTML(
(function () {
  "use strict";
  const QUESTIONS = ["diversity", "human_likeness", "smoothness"];
  // A fresh order for every rater (Fisher–Yates over crypto-random numbers where available).
  function randomBelow(n) {
    if (window.crypto && window.crypto.getRandomValues) {
      const a = new Uint32Array(1);
      window.crypto.getRandomValues(a);
      return a[0] % n;
    }
    return Math.floor(Math.random() * n);
  }
  const order = PAIRS.map(function (p) { return p.id; });
  for (let i = order.length - 1; i > 0; --i) {
    const j = randomBelow(i + 1);
    const t = order[i]; order[i] = order[j]; order[j] = t;
  }
  const byId = {};
  PAIRS.forEach(function (p) { byId[p.id] = p; });
  const answers = {};  // id → {diversity, human_likeness, smoothness}
  let position = 0;
  const $ = function (id) { return document.getElementById(id); };
  $("pair-count").textContent = String(PAIRS.length);

  function checked(name) {
    const input = document.querySelector('input[name="' + name + '"]:checked');
    return input ? input.value : null;
  }
  function save() {
    const id = order[position];
    answers[id] = {};
    QUESTIONS.forEach(function (q) { answers[id][q] = checked(q); });
  }
  function show() {
    const id = order[position];
    $("progress").textContent = "Video " + (position + 1) + " of " + order.length;
    $("video").src = "../" + byId[id].video;
    $("video").setAttribute("data-pair", id);
    QUESTIONS.forEach(function (q) {
      document.querySelectorAll('input[name="' + q + '"]').forEach(function (input) {
        input.checked = !!(answers[id] && answers[id][q] === input.value);
      });
    });
    $("back").disabled = position === 0;
    $("next").disabled = checked("diversity") === null;
    $("next").textContent = position === order.length - 1 ? "Finish" : "Next";
  }
  function finish() {
    const document_ = {
      format: "gesturegen-study-answers", version: 1,
      rater: $("rater").value.trim(),
      submitted: new Date().toISOString(),
      order: order.slice(),
      answers: order.map(function (id) {
        return { pair: id, diversity: answers[id].diversity,
                 human_likeness: answers[id].human_likeness, smoothness: answers[id].smoothness };
      })
    };
    const blob = new Blob([JSON.stringify(document_, null, 2)], { type: "application/json" });
    const link = $("export");
    link.href = URL.createObjectURL(blob);
    const safe = document_.rater.replace(/[^A-Za-z0-9_-]+/g, "_");
    link.download = "answers" + (safe ? "_" + safe : "") + ".json";
    $("question").classList.add("hidden");
    $("done").classList.remove("hidden");
  }
  document.querySelectorAll('input[type="radio"]').forEach(function (input) {
    input.addEventListener("change", function () { $("next").disabled = checked("diversity") === null; });
  });
  $("start").addEventListener("click", function () {
    $("intro").classList.add("hidden");
    $("question").classList.remove("hidden");
    show();
  });
  $("back").addEventListener("click", function () { save(); position -= 1; show(); });
  $("next").addEventListener("click", function () {
    if (checked("diversity") === null) return;
    save();
    if (position === order.length - 1) { finish(); return; }
    position += 1;
    show();
  });
})();
</script>
</body>
</html>
)HTML";

std::string replace_all(std::string text, const std::string& token, const std::string& value) {
  for (std::size_t at = text.find(token); at != std::string::npos; at = text.find(token, at + value.size()))
    text.replace(at, token.size(), value);
  return text;
}


}  // namespace

std::string questionnaire_html(const StudyKey& key, const std::string& title) {
  nlohmann::json pairs = nlohmann::json::array();
  for (const StudyPair& pair : key.pairs) pairs.push_back({{"id", pair.id}, {"video", pair.video}});
  // "</" cannot end the script early: JSON-escape the slash.
  const std::string pairs_js = replace_all(pairs.dump(), "</", "<\\/");
  std::string page = replace_all(kPageHead, "@TITLE@", escape_markup(title));
  page = replace_all(page, "@PAIRS@", pairs_js);
  return page + kPageScript;
}

void write_questionnaire(const std::filesystem::path& study_dir, const StudyKey& key, const std::string& title) {
  const std::filesystem::path folder = study_dir / "questionnaire";
  std::filesystem::create_directories(folder);
  write_text_atomically(folder / "index.html", questionnaire_html(key, title));
}

}  // namespace gesturegen::study
