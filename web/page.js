// The page's few browser-side habits, loaded before viser's client.
//
// 1. The address. A link to the page may carry settings: "/?preset=paper-gains" or
//    "/#<request as compact JSON>". viser's client derives its websocket from the page's
//    address and cannot connect with a "#" in it, so the address is handed to the server in
//    a cookie (sent with the websocket's handshake) and the bar is cleaned before viser
//    starts. The server then writes the tab's current request into an element marked
//    data-page-address, and this script puts it back in the bar ("#…"), so reload and
//    Copy link keep the settings. The canvas width in CSS pixels travels the same way:
//    viser reports device pixels only.
// 2. The keys: Space runs, pauses and resumes; R resets; ← and → kick the cart. Never while
//    the user types in an input.
// 3. A number input left empty or holding no number (letters are dropped as they are
//    typed, and viser then keeps the last number without a word) is marked invalid, in
//    Mantine's own error style, until it holds a number again.
// 4. A chart that received its data while its tab was hidden had its axes laid out on a
//    width of 0, and uPlot lays them out again only when a scale or the size changes: its
//    time axis kept no ticks, labels or grid once shown. When a tab is shown, its charts'
//    axes are laid out again (viser's pinned client lists its uPlot charts under
//    window.__viserTestpoints.uplots).
(() => {
  "use strict";
  const COOKIE = "; path=/; SameSite=Strict";
  const remember = (address) => {
    document.cookie = "cartpole_page=" + encodeURIComponent(address) + COOKIE;
  };
  remember(window.location.search + window.location.hash);
  document.cookie = "cartpole_width=" + Math.round(window.innerWidth) + COOKIE;
  if (window.location.search || window.location.hash) {
    window.history.replaceState(null, "", window.location.pathname);
  }

  let shown = null;
  const follow = () => {
    const marker = document.querySelector("[data-page-address]");
    const address = marker ? marker.getAttribute("data-page-address") : null;
    if (address === null || address === shown) return;
    shown = address;
    window.history.replaceState(null, "", window.location.pathname + address);
    remember(address); // a reconnect restores the same settings
  };
  new MutationObserver(follow).observe(document.documentElement, {
    subtree: true,
    childList: true,
    attributes: true,
    attributeFilter: ["data-page-address"],
  });

  const button = (text) =>
    [...document.querySelectorAll("button")].find(
      (b) => b.textContent.trim() === text && !b.disabled,
    );
  const typing = (target) =>
    target instanceof HTMLElement &&
    (target.isContentEditable || ["INPUT", "TEXTAREA", "SELECT"].includes(target.tagName));
  const status = () =>
    [...document.querySelectorAll("p")].find((p) => p.textContent.startsWith("Outcome:"));
  const KEYS = {
    " ": () => {
      const text = status()?.textContent ?? "";
      if (button("Resume")) return button("Resume");
      if (text.includes("running")) return button("Pause");
      return button("Run");
    },
    r: () => button("Reset"),
    R: () => button("Reset"),
    ArrowLeft: () => button("Kick ←"),
    ArrowRight: () => button("Kick →"),
  };
  const NOT_A_NUMBER = "Not a number: the run still uses the last valid value.";
  const numberInput = (target) =>
    target instanceof HTMLInputElement && target.closest(".mantine-NumberInput-root") !== null;
  const check = (input) => {
    const text = input.value.trim();
    const bad = text === "" || !Number.isFinite(Number(text.replace(/,/g, "")));
    if (bad) {
      input.setAttribute("aria-invalid", "true");
      input.setAttribute("data-error", "true");
      input.title = NOT_A_NUMBER;
    } else if (input.getAttribute("aria-invalid") === "true") {
      input.removeAttribute("aria-invalid");
      input.removeAttribute("data-error");
      input.removeAttribute("title");
    }
  };
  document.addEventListener("focusout", (event) => {
    if (numberInput(event.target)) check(event.target);
  });
  document.addEventListener("input", (event) => {
    if (numberInput(event.target) && event.target.getAttribute("aria-invalid")) check(event.target);
  });

  const relayCharts = () => {
    for (const entry of Object.values(window.__viserTestpoints?.uplots ?? {})) {
      const chart = entry.chart;
      if (chart.root.isConnected && chart.root.offsetParent !== null) chart.redraw(false, true);
    }
  };
  const tabShown = (event) => {
    if (!(event.target instanceof Element) || !event.target.closest("[role=tab]")) return;
    // once the tab's panel is displayed and its charts have taken their width (viser
    // resizes them from a ResizeObserver, a few frames later)
    for (const delay of [50, 250, 600]) setTimeout(relayCharts, delay);
  };
  document.addEventListener("click", tabShown);
  document.addEventListener("keyup", tabShown); // the arrow keys move between tabs too

  window.addEventListener("keydown", (event) => {
    if (event.ctrlKey || event.metaKey || event.altKey || typing(event.target)) return;
    const find = KEYS[event.key];
    if (!find) return;
    const target = find();
    event.preventDefault(); // no page scroll on Space or the arrows
    // A focused button would also take Space as its own click when the key comes up.
    if (event.target instanceof HTMLButtonElement) event.target.blur();
    if (target) target.click();
  });
})();
