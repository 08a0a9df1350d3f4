// confiner's page: the two tabs. Everything else is htmx (htmx.min.js, served here too).
document.addEventListener("DOMContentLoaded", function () {
  var buttons = document.querySelectorAll("nav.tabs button[data-tab]");
  buttons.forEach(function (button) {
    button.addEventListener("click", function () {
      buttons.forEach(function (other) {
        var chosen = other === button;
        other.setAttribute("aria-selected", chosen ? "true" : "false");
        document.getElementById("tab-" + other.dataset.tab).hidden = !chosen;
      });
    });
  });
});
