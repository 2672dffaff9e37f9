//! Self-contained HTML report pages: one page that opens offline, with its styles, its
//! charting library (uPlot, vendored in `assets/uplot`), its images and its data inside.
//! Interactive charts zoom by dragging (double-click resets) and show values on hover;
//! tables and text carry the rest. [`crate::run::report`] builds the report of a run
//! folder; [`crate::soil_report`] those of the compression test, the fit and the sweep.
//!
//! The page checks itself when it opens: it counts the charts it drew and the script errors
//! and console errors it saw, and says so in `<body data-report-status="ok" data-charts="N">` (or `"errors"`),
//! which the headless-browser check of `.ci/run` reads.

use base64::Engine;
use std::fmt::Write;

const UPLOT_JS: &str = include_str!("../assets/uplot/uPlot.iife.min.js");
const UPLOT_CSS: &str = include_str!("../assets/uplot/uPlot.min.css");

const STYLE: &str = "
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,sans-serif;margin:0 auto;max-width:1100px;padding:1.5em;color:#1d2733;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em}h2{border-bottom:2px solid #d6dde5;padding-bottom:.2em;margin-top:1.6em}
h3{margin-bottom:.3em}.sub{color:#5b6b7c;margin-top:0}
table{border-collapse:collapse;margin:.5em 0 1em;font-size:.92em}
th,td{border:1px solid #d6dde5;padding:.25em .6em;text-align:left;vertical-align:top}
th{background:#eef2f6}td.num{text-align:right;font-variant-numeric:tabular-nums}
.cards{display:flex;flex-wrap:wrap;gap:.8em;margin:.6em 0}
.card{border:1px solid #d6dde5;border-radius:6px;padding:.6em 1em;min-width:11em;background:#f8fafc}
.card .v{font-size:1.5em;font-weight:600}.card .l{color:#5b6b7c;font-size:.85em}
.ok{color:#17803d}.bad{color:#b42318}
figure{margin:.6em 0 1.2em}figure img{max-width:100%;border:1px solid #d6dde5}
figcaption{color:#5b6b7c;font-size:.9em}
pre{background:#f4f6f8;border:1px solid #d6dde5;padding:.8em;overflow:auto;font-size:.85em;max-height:32em}
.chart{margin:.4em 0 1.4em}.note{color:#5b6b7c;font-size:.9em}
";

/// The script that draws the charts from their embedded data and reports on itself.
const DRAW: &str = r#"
(function(){
  var errors=[];
  window.addEventListener('error',function(e){errors.push(String(e.message));});
  var consoleError=console.error;
  console.error=function(){errors.push(Array.prototype.join.call(arguments,' '));consoleError.apply(console,arguments);};
  var drawn=0,plots=[];
  function fmt(v){if(v==null)return '';if(v===0)return '0';var a=Math.abs(v);
    return (a<1e-2||a>=1e5)?v.toExponential(2):String(+v.toPrecision(4));}
  // A log axis leaves the splits it does not label null.
  function ticks(u,splits){return splits.map(fmt);}
  var colours=['#1f77b4','#d62728','#2ca02c','#ff7f0e','#9467bd','#8c564b','#e377c2','#17becf','#7f7f7f','#bcbd22'];
  document.querySelectorAll('script[type="application/json"][data-chart]').forEach(function(s){
    try{
      var c=JSON.parse(s.textContent);
      var el=document.getElementById(s.dataset.chart);
      var series=[{label:c.x}];
      c.labels.forEach(function(l,k){series.push({label:l,stroke:colours[k%colours.length],width:1.5,spanGaps:true,
        points:{show:c.points}});});
      var opts={width:Math.min(el.clientWidth||900,1050),height:320,title:c.title,series:series,
        scales:{x:{time:false},y:{distr:c.log_y?3:1}},
        axes:[{label:c.x,values:ticks},{label:c.y,size:70,values:ticks}]};
      plots.push([c.title,new uPlot(opts,c.data,el)]);
    }catch(e){errors.push(String(e));}
  });
  // Once laid out: a plot area that did not size (a scale it could not range) is an error.
  setTimeout(function(){
    plots.forEach(function(p){
      var area=p[1].over.getBoundingClientRect();
      if(area.width>50&&area.height>50)drawn++;else errors.push('chart "'+p[0]+'" has no plot area');
    });
    var b=document.body;
    b.dataset.charts=String(drawn);
    b.dataset.reportStatus=errors.length?'errors':'ok';
    if(errors.length){document.getElementById('report-errors').textContent='Script errors: '+errors.join('; ');}
  },100);
})();
"#;

/// Escapes text for HTML.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// A chart: series of (x, y) points drawn as lines over one x axis.
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<(String, Vec<(f64, f64)>)>,
    pub log_y: bool,
    /// Draw the points as well as the lines (for few points).
    pub points: bool,
}

impl Chart {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            log_y: false,
            points: false,
        }
    }

    pub fn series(mut self, label: &str, points: Vec<(f64, f64)>) -> Self {
        self.series.push((label.into(), points));
        self
    }

    /// The data as uPlot takes it: the union of the x values, sorted, and one y array a
    /// series, null where a series has no point at that x.
    fn data_json(&self) -> String {
        let mut xs: Vec<f64> = self
            .series
            .iter()
            .flat_map(|(_, p)| p.iter().map(|q| q.0))
            .filter(|x| x.is_finite())
            .collect();
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        let number = |v: f64| {
            if v.is_finite() {
                format!("{v}")
            } else {
                "null".into()
            }
        };
        let mut out = format!(
            "[[{}]",
            xs.iter().map(|&x| number(x)).collect::<Vec<_>>().join(",")
        );
        for (_, points) in &self.series {
            let mut ys = vec!["null".to_string(); xs.len()];
            for &(x, y) in points {
                if let Ok(k) = xs.binary_search_by(|v| v.total_cmp(&x)) {
                    ys[k] = number(y);
                }
            }
            let _ = write!(out, ",[{}]", ys.join(","));
        }
        out + "]"
    }
}

/// A JSON string literal.
fn json_string(s: &str) -> String {
    serde_json::Value::String(s.into()).to_string()
}

/// A report page under construction: its HTML body, section by section.
pub struct Page {
    title: String,
    body: String,
    charts: usize,
}

impl Page {
    /// A page with a title and a line under it.
    pub fn new(title: &str, subtitle: &str) -> Self {
        let mut body = String::new();
        let _ = write!(
            body,
            "<h1>{}</h1>\n<p class=\"sub\">{}</p>\n<p id=\"report-errors\" class=\"bad\"></p>\n",
            escape(title),
            escape(subtitle)
        );
        Page {
            title: title.into(),
            body,
            charts: 0,
        }
    }

    pub fn heading(&mut self, text: &str) {
        let _ = writeln!(self.body, "<h2>{}</h2>", escape(text));
    }

    pub fn subheading(&mut self, text: &str) {
        let _ = writeln!(self.body, "<h3>{}</h3>", escape(text));
    }

    pub fn paragraph(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p>{}</p>", escape(text));
    }

    pub fn note(&mut self, text: &str) {
        let _ = writeln!(self.body, "<p class=\"note\">{}</p>", escape(text));
    }

    /// Headline numbers as cards: (label, value, class: "", "ok" or "bad").
    pub fn cards(&mut self, cards: &[(&str, String, &str)]) {
        self.body.push_str("<div class=\"cards\">");
        for (label, value, class) in cards {
            let _ = write!(
                self.body,
                "<div class=\"card\"><div class=\"v {class}\">{}</div><div class=\"l\">{}</div></div>",
                escape(value),
                escape(label)
            );
        }
        self.body.push_str("</div>\n");
    }

    /// A table; cells that parse as numbers are right-aligned.
    pub fn table(&mut self, header: &[&str], rows: &[Vec<String>]) {
        self.body.push_str("<table>");
        if header.iter().any(|h| !h.is_empty()) {
            self.body.push_str("<tr>");
            for h in header {
                let _ = write!(self.body, "<th>{}</th>", escape(h));
            }
            self.body.push_str("</tr>\n");
        }
        for row in rows {
            self.body.push_str("<tr>");
            for cell in row {
                let numeric = cell.trim().parse::<f64>().is_ok();
                let class = if numeric { " class=\"num\"" } else { "" };
                let _ = write!(self.body, "<td{class}>{}</td>", escape(cell));
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</table>\n");
    }

    /// A two-column table of names and values.
    pub fn facts(&mut self, rows: &[(&str, String)]) {
        let rows: Vec<Vec<String>> = rows
            .iter()
            .map(|(k, v)| vec![k.to_string(), v.clone()])
            .collect();
        self.table(&["", ""], &rows);
    }

    /// A PNG image, embedded.
    pub fn image(&mut self, png: &[u8], caption: &str) {
        let data = base64::engine::general_purpose::STANDARD.encode(png);
        let _ = writeln!(
            self.body,
            "<figure><img alt=\"{0}\" src=\"data:image/png;base64,{data}\"><figcaption>{0}</figcaption></figure>",
            escape(caption)
        );
    }

    /// Preformatted text (a case file).
    pub fn code(&mut self, text: &str) {
        let _ = writeln!(self.body, "<pre>{}</pre>", escape(text));
    }

    /// An interactive chart.
    pub fn chart(&mut self, chart: &Chart) {
        let id = format!("chart-{}", self.charts);
        self.charts += 1;
        let labels: Vec<String> = chart.series.iter().map(|(l, _)| json_string(l)).collect();
        // A log axis only for positive data spanning more than a decade: uPlot cannot size
        // a log axis whose data is one value.
        let ys = chart.series.iter().flat_map(|(_, p)| p.iter().map(|q| q.1));
        let (lo, hi) = ys
            .filter(|y| y.is_finite())
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), y| {
                (lo.min(y), hi.max(y))
            });
        let log_y = chart.log_y && lo > 0.0 && hi > 10.0 * lo;
        let spec = format!(
            "{{\"title\":{},\"x\":{},\"y\":{},\"log_y\":{},\"points\":{},\"labels\":[{}],\"data\":{}}}",
            json_string(&chart.title),
            json_string(&chart.x_label),
            json_string(&chart.y_label),
            log_y,
            chart.points,
            labels.join(","),
            chart.data_json()
        );
        // `</` cannot end the script early: JSON escapes it as `<\/`.
        let spec = spec.replace("</", "<\\/");
        let _ = writeln!(
            self.body,
            "<div class=\"chart\" id=\"{id}\"></div>\n<script type=\"application/json\" data-chart=\"{id}\">{spec}</script>"
        );
    }

    /// The number of charts on the page.
    pub fn chart_count(&self) -> usize {
        self.charts
    }

    /// The whole page.
    pub fn html(&self) -> String {
        format!(
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>{}</title>\n<style>{UPLOT_CSS}</style>\n<style>{STYLE}</style>\n<script>{UPLOT_JS}</script>\n</head>\n<body data-report-status=\"loading\">\n{}\n<p class=\"note\">Written by jetgrout {}. Charts: drag to zoom, double-click to reset; values follow the cursor.</p>\n<script>{DRAW}</script>\n</body>\n</html>\n",
            escape(&self.title),
            self.body,
            env!("CARGO_PKG_VERSION")
        )
    }
}

/// A number with `digits` significant digits, for tables.
pub fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&magnitude) {
        return format!("{:.*e}", digits.saturating_sub(1), v);
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A page holds its chart data, escapes text, and embeds its library: no address of
    /// the network in it.
    #[test]
    fn a_page_is_self_contained_and_escaped() {
        let mut page = Page::new("A <test>", "sub");
        page.chart(
            &Chart::new("c", "x", "y")
                .series("a", vec![(0.0, 1.0), (1.0, 2.0)])
                .series("b</script>", vec![(0.5, f64::NAN)]),
        );
        page.code("x < y & z");
        let html = page.html();
        assert!(html.contains("<title>A &lt;test&gt;</title>"));
        assert!(html.contains("\"data\":[[0,0.5,1],[1,null,2],[null,null,null]]"));
        assert!(html.contains("b<\\/script>"));
        assert!(html.contains("x &lt; y &amp; z"));
        assert!(html.contains("uPlot"));
        assert!(!html.contains("src=\"http") && !html.contains("href=\"http"));
        assert_eq!(page.chart_count(), 1);
        // A log axis for data over decades, a linear one for data of one value.
        let mut log = Chart::new("dt", "t", "dt").series("a", vec![(0.0, 1e-6), (1.0, 1e-3)]);
        log.log_y = true;
        let mut flat = Chart::new("dt", "t", "dt").series("a", vec![(0.0, 1e-3), (1.0, 1e-3)]);
        flat.log_y = true;
        page.chart(&log);
        page.chart(&flat);
        let html = page.html();
        assert_eq!(html.matches("\"log_y\":true").count(), 1);
    }

    #[test]
    fn numbers_keep_their_significant_digits() {
        assert_eq!(sig(0.94912, 3), "0.949");
        assert_eq!(sig(1234.6, 3), "1235");
        assert_eq!(sig(2.5e-7, 2), "2.5e-7");
        assert_eq!(sig(0.0, 3), "0");
    }
}
